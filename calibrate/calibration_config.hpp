#pragma once
// [calibration] table -> CalibrationSpec and the measured curve:
//   measured_curve = "../curves/alginate_5gL.csv"
//   fit = ["yield_strain", "softening_ratio", "interlocking_ratio"]   # keys of the bond law (default: all)
//   lower = [...], upper = [...]                                      # bounds of the fitted parameters
//   initial_step = 0.05, xtol_rel = 1e-4, ftol_rel = 1e-4, max_evaluations = 0 (200 per parameter)
//   fit_modulus = true, modulus_window = [0.01, 0.04], modulus_tolerance = 0.005, max_modulus_runs = 3
#include <string>

#include "calibrate/calibration.hpp"
#include "kernel/io/config.hpp"

namespace aerobpm {

struct CalibrationConfig {
  CalibrationSpec spec;
  std::string measured_curve;  // resolved path
};

CalibrationConfig read_calibration_config(const ConfigTable& root, const BondLawChoice& law, const std::string& base_dir);
std::string describe_calibration_keys();

}  // namespace aerobpm
