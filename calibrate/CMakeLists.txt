# The calibration library (measured curves, the Eq. 3 cost, modulus, the two-step fit with NLopt, the evaluation
# log, prediction).
add_library(aerobpm_calibrate
  calibration.cpp
  cost.cpp
  evaluation_log.cpp
  fidelity_study.cpp
  global_design.cpp
  measured_curve.cpp
  modulus.cpp
  report.cpp
  calibration_config.cpp
  calibration_job.cpp
  power_law.cpp
  prediction.cpp
  prediction_job.cpp
  profile.cpp
  uncertainty.cpp
)
target_link_libraries(aerobpm_calibrate PUBLIC aerobpm_experiments PRIVATE NLopt::nlopt)
