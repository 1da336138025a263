# The calibration library (curves, cost, fitting, prediction) and the command-line driver.
add_executable(aerobpm
  cli/main.cpp
  cli/common.cpp
  cli/cmd_compress.cpp
  cli/cmd_generate.cpp
)
target_link_libraries(aerobpm PRIVATE aerobpm_experiments CLI11::CLI11 spdlog::spdlog)
