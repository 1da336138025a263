# The calibration library (measured curves, the Eq. 3 cost, modulus, the two-step fit with NLopt, the evaluation
# log, prediction).
# The search of step 2 (the methods of optimizer.hpp and the box's design): a shared library of its own, built for
# the distribution's instruction set, with its inline functions hidden. pagmo's CMA-ES and xNES hold Eigen
# matrices that the Debian build of pagmo allocates for 16-byte alignment; code inlined from pagmo's headers
# copies and frees them. Built with -march=native (AVX-512: 64-byte alignment), Eigen's inline code would free
# them by the other rule and corrupt the heap; kept apart, every Eigen call on them follows pagmo's build.
add_library(aerobpm_search SHARED
  global_design.cpp
  optimizer.cpp
)
set_target_properties(aerobpm_search PROPERTIES AEROBPM_BASELINE_ISA ON CXX_VISIBILITY_PRESET hidden
                                                VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(aerobpm_search PUBLIC aerobpm_flags PRIVATE NLopt::nlopt Pagmo::pagmo fmt::fmt)

add_library(aerobpm_calibrate
  assessment.cpp
  calibration.cpp
  space_mapping.cpp
  space_mapping_config.cpp
  cost.cpp
  evaluation_log.cpp
  fidelity_study.cpp
  measured_curve.cpp
  modulus.cpp
  objective.cpp
  report.cpp
  calibration_config.cpp
  calibration_job.cpp
  posterior.cpp
  posterior_stage.cpp
  power_law.cpp
  power_law_config.cpp
  joint_curves.cpp
  prediction.cpp
  prediction_job.cpp
  profile.cpp
  texture_analyser.cpp
  uncertainty.cpp
  valley_check.cpp
)
target_link_libraries(aerobpm_calibrate PUBLIC aerobpm_experiments aerobpm_search PRIVATE NLopt::nlopt)
