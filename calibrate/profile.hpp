#pragma once
// The cost profile around a calibrated optimum (docs/identifiability.md): each fitted bond law parameter is
// multiplied by (1 + step) for every step, the others kept, and the Eq. 3 cost recorded. Shows which
// parameters the curve determines well.
#include <functional>
#include <string>
#include <vector>

#include "calibrate/calibration_config.hpp"
#include "calibrate/cost.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/outputs.hpp"
#include "kernel/ranks.hpp"

namespace aerobpm {

struct ProfilePoint {
  std::string parameter;  // its config key
  double step = 0.0;      // relative
  double value = 0.0;     // in config units
  CostTerms cost;
};

// The cost of a model (e.g. the Eq. 3 distance of its simulated curve to the measured one), or of several
// independent models at once (which may spread them over ranks), in their order.
using ModelCost = std::function<CostTerms(const ModelSpec&)>;
using ModelCosts = std::function<std::vector<CostTerms>(const std::vector<ModelSpec>&)>;

// The default relative steps: -30 % to +30 %.
std::vector<double> default_profile_steps();

// Throws std::invalid_argument when a step would move a fitted parameter outside its declared range (naming the
// step, the parameter and the range).
void check_profile_steps(const ModelSpec& optimum, const std::vector<std::size_t>& fit, const std::vector<double>& steps);

// Evaluates every (parameter, step), after checking the steps, in one call of `costs`; the optimum itself
// (step 0) is evaluated once for all parameters.
std::vector<ProfilePoint> cost_profile(const ModelSpec& optimum, const std::vector<std::size_t>& fit,
                                       const std::vector<double>& steps, const ModelCosts& costs);
// The same with a cost of one model at a time.
std::vector<ProfilePoint> cost_profile(const ModelSpec& optimum, const std::vector<std::size_t>& fit,
                                       const std::vector<double>& steps, const ModelCost& cost);

// profile.csv: a row per point, with the cost relative to `area` (the area under the measured curve).
std::string profile_csv(const std::vector<ProfilePoint>& points, double area, const std::string& around);

struct ProfileJob {
  ExperimentConfig config;  // its model is the optimum
  std::string optimum_file; // where the optimum came from (the model file, or the config)
  CompressionSpec compression;
  CalibrationConfig calibration;
  std::vector<double> steps;
};

ProfileJob read_profile_job(const std::string& path, const ExperimentOverrides& overrides,
                            std::vector<double> steps = default_profile_steps());

struct ProfileJobResult {
  std::vector<ProfilePoint> points;
  std::string csv, png;
};

// Makes the specimens, runs the profile, writes profile.csv and profile.png into the output folder. Every
// (point, specimen) is an item spread over the ranks; the root alone locks the folder and writes.
ProfileJobResult run_profile_job(const ProfileJob& job, const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
