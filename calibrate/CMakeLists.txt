if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_generate.cpp)  # TEMP until the generator lands
# The calibration library (curves, cost, fitting, prediction) and the command-line driver.
add_executable(aerobpm
  cli/main.cpp
  cli/cmd_generate.cpp
)
target_link_libraries(aerobpm PRIVATE aerobpm_kernel CLI11::CLI11 spdlog::spdlog)
endif()
