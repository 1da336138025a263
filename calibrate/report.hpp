#pragma once
// Outputs of a calibration, written atomically into the output folder:
//   fitted.toml            the fitted model ([model] table: loadable by `compress --model` and `predict`)
//   history.csv            every evaluation: parameters, cost, best so far, wall time
//   fit.csv / fit.h5 ...   the fitted mean curve (and final states) as from `compress`
//   fit.png, cost.png      measured vs fitted curves; cost against evaluation
//   posterior.csv/.png     samples of the posterior and their corner plot (when the calibration computed one)
//   report.md              a short report with the numbers and the figures
#include <string>

#include "calibrate/calibration.hpp"
#include "experiments/model_file.hpp"

namespace aerobpm {

struct CalibrationOutputs {
  std::string fitted_toml, history_csv, fit_csv, fit_png, cost_png, report_md;
  std::string posterior_csv, posterior_png;  // empty without a posterior (png: or without its plot)
};

CalibrationOutputs write_calibration_outputs(const std::string& dir, const CalibrationResult& r,
                                             const CalibrationProblem& p, const EvaluationLog& log,
                                             const std::string& config_path, const std::string& config_text,
                                             const std::vector<std::uint64_t>& seeds,
                                             const std::vector<std::string>& warnings = {});

}  // namespace aerobpm
