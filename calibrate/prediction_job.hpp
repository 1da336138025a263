#pragma once
// `aerobpm predict`: the [prediction] schema (calibrated model, Eq. 1 data or coefficients, reference density,
// targets; the keys: describe_prediction_keys()), the prediction of every target and the report.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calibrate/prediction.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm {

struct PredictionConfig {
  std::string model_file;
  PowerLaw law;
  std::string power_law_data;          // empty: a and b given
  std::optional<std::pair<double, double>> data_densities;  // the data's lowest and highest density (kg/m^3)
  double reference_density = 0.0;      // kg/m^3 (0 until read: from the calibration curve's header)
  double yield_stress_exponent = 0.0;  // stress-based yield only: sigma_y ~ (E ratio)^this
  int band_samples = 0;                // prediction bands from this many posterior samples (0: none)
  std::vector<PredictionTarget> targets;
  // The posterior's samples (posterior.csv beside the model file), read when band_samples > 0.
  std::optional<PosteriorSamples> posterior;
};

// [prediction] of root; model_override (from --model) wins over its `model`, and band_samples_option (the text of
// --band-samples, checked against the key's range) over its `band_samples`.
PredictionConfig read_prediction_config(const ConfigTable& root, const std::string& base_dir,
                                        const std::string& model_override,
                                        const std::optional<std::string>& band_samples_option = {});

struct PredictionJob {
  ExperimentConfig config;  // its model is the calibrated one
  CompressionSpec compression;
  PredictionConfig prediction;
};

// The keys of [prediction], [prediction.power_law] and [[prediction.target]], as Markdown (for --help).
std::string describe_prediction_keys();

PredictionJob read_prediction_job(const std::string& path, const ExperimentOverrides& overrides = {},
                                  const std::optional<std::string>& band_samples_option = {});
// The same for a document already in memory (read_experiment_config); `path` names it.
PredictionJob read_prediction_job(ConfigTable root, const std::string& path, const std::string& base_dir,
                                  const ExperimentOverrides& overrides = {});

struct PredictionJobResult {
  std::vector<PredictionItem> items;
  std::vector<ResultPaths> paths;  // per target
  std::string figure, report;      // prediction.png, prediction.md
};

// Runs every target, writes predicted_<name>.* per target (and band_<name>.csv), one figure with every curve and
// prediction.md. The runs are spread over the ranks; the root writes the files.
PredictionJobResult run_prediction_job(const PredictionJob& job, const Ranks& ranks = Ranks::single());

// prediction.md: Eq. 1, the model, and a row per target (densities, moduli, residual strains, distances; the
// bands' when given).
std::string prediction_report(const PredictionConfig& c, const std::vector<PredictionItem>& items);
// band_<name>.csv: strain, the 5 %, 50 % and 95 % quantiles (MPa), branch.
std::string band_csv(const PredictionBand& band);

// Eq. 1 is fitted over the data's densities: outside them it is an extrapolation. The densities of the targets
// and the reference that lie outside, as "0.5 g/L (20 kg/m^3)" phrases; empty when a and b were given.
std::vector<std::string> extrapolated_densities(const PredictionConfig& c);

// A file-name-safe form of a target name ("0.5 g/L" -> "0_5_g_L").
std::string file_stem(const std::string& name);

}  // namespace aerobpm
