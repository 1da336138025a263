#pragma once
// Prediction across crosslinking degrees (docs/model.md section 6): from a model calibrated at density rho_ref, the
// bond and particle moduli are scaled by E(rho)/E(rho_ref) of the Eq. 1 power law; the bond law parameters stay as
// calibrated (eps_y, beta, alpha; or sigma_y, beta, alpha for the stress-based yield). Each target runs the
// compression (its punch speed scaled by sqrt(E(rho)/E(rho_ref)), so that every density is equally quasi-static)
// and, when its measured curve is given, reports the Eq. 3 distance to it.
#include <optional>
#include <string>
#include <vector>

#include "calibrate/cost.hpp"
#include "calibrate/power_law.hpp"
#include "experiments/compression.hpp"

namespace aerobpm {

struct PredictionTarget {
  std::string name;            // e.g. "0.5 g/L"
  double density = 0.0;        // kg/m^3
  std::string measured_curve;  // optional
};

// The prediction band of a target: the compression of each posterior sample's law (E_b as calibrated), its 5 %,
// 50 % and 95 % quantiles at every strain of the prediction's own curve, branch by branch.
struct PredictionBand {
  std::size_t samples = 0;
  Curve lower, median, upper;  // stress_std empty
  std::optional<CostTerms> median_cost;  // the median curve's Eq. 3 distance to the measured one
  double inside_share = 0.0;             // of the measured points, those inside [lower, upper]
};
struct PredictionItem {
  PredictionTarget target;
  double modulus_ratio = 1.0;  // E(rho) / E(rho_ref)
  ModelSpec model;
  EnsembleRun run;
  double simulated_modulus = 0.0, measured_modulus = 0.0;  // Pa (measured: 0 without a curve)
  double residual_strain = 0.0;                            // mean over the specimens
  double measured_residual_strain = 0.0;                   // where the measured unloading ends (with a curve)
  std::optional<CostTerms> cost;
  double measured_area = 0.0;
  std::optional<PredictionBand> band;  // with [prediction] band_samples
};

// The model for density rho: moduli scaled by r = law.ratio(rho, rho_ref), everything else unchanged; with the
// stress-based yield, sigma_y is scaled by r^yield_stress_exponent (0: kept; 1: the strain-based law's scaling).
ModelSpec model_at_density(const ModelSpec& calibrated, const PowerLaw& law, double rho, double rho_ref,
                           double yield_stress_exponent = 0.0);

PredictionItem predict_one(const std::vector<Specimen>& specimens, const ModelSpec& calibrated, const PowerLaw& law,
                           double rho_ref, const PredictionTarget& target, const CompressionSpec& compression,
                           Progress& progress = Progress::silent(), double yield_stress_exponent = 0.0,
                           const Ranks& ranks = Ranks::single());

// Samples of the calibration's posterior (posterior.csv beside its fitted.toml): the law parameters by key.
struct PosteriorSamples {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // per sample, in the order of names (SI)
};
PosteriorSamples read_posterior_samples(const std::string& path);

// The K sample runs are one batch spread over the ranks.
PredictionBand predict_band(const std::vector<Specimen>& specimens, const PredictionItem& item,
                            const PosteriorSamples& samples, std::size_t count, const CompressionSpec& compression,
                            double yield_stress_exponent, const Ranks& ranks = Ranks::single());
// The q-quantile of values (linear between order statistics; values are sorted in place).
double quantile(std::vector<double>& values, double q);

}  // namespace aerobpm
