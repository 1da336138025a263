# The calibration library (measured curves, the Eq. 3 cost, modulus, the two-step fit with NLopt, the evaluation
# log, prediction) and the command-line driver.
add_library(aerobpm_calibrate
  calibration.cpp
  cost.cpp
  evaluation_log.cpp
  measured_curve.cpp
  modulus.cpp
  report.cpp
  calibration_config.cpp
  power_law.cpp
  prediction.cpp
)
target_link_libraries(aerobpm_calibrate PUBLIC aerobpm_experiments PRIVATE NLopt::nlopt)

add_executable(aerobpm
  cli/main.cpp
  cli/common.cpp
  cli/cmd_bend.cpp
  cli/cmd_calibrate.cpp
  cli/cmd_compress.cpp
  cli/cmd_distance.cpp
  cli/cmd_generate.cpp
  cli/cmd_predict.cpp
  cli/cmd_profile.cpp
  cli/cmd_study.cpp
)
target_link_libraries(aerobpm PRIVATE aerobpm_calibrate CLI11::CLI11 spdlog::spdlog)
