#pragma once
// [calibration] table -> CalibrationSpec and the measured curve:
//   measured_curve = "../curves/alginate_5gL.csv"
//   fit = ["yield_strain", "softening_ratio", "interlocking_ratio"]   # keys of the bond law (default: all)
//   lower = [...], upper = [...]                                      # bounds of the fitted parameters
//   initial_step, xtol_rel, ftol_rel, max_evaluations, restarts, restart_step    # the simplex
//   fit_modulus, modulus_window = [from, to], modulus_tolerance, max_modulus_runs  # step 1
#include <string>

#include "calibrate/calibration.hpp"
#include "io/config.hpp"

namespace aerobpm {

struct CalibrationConfig {
  CalibrationSpec spec;
  std::string measured_curve;  // resolved path
};

// The key tables of [calibration.power_law] and [[calibration.curve]] (joint_curves.hpp) for --help.
std::string describe_joint_keys();

// The declared scalar keys of [calibration].
Fields<CalibrationSpec> calibration_params();
CalibrationConfig read_calibration_config(const ConfigTable& root, const BondLaw& law, const std::string& base_dir);
std::string describe_calibration_keys();

}  // namespace aerobpm
