#pragma once
// `aerobpm calibrate`: a calibration config read whole, its evaluation log opened (resuming what it holds), the
// two-step fit run and its outputs written.
#include <optional>
#include <string>

#include "calibrate/calibration.hpp"
#include "calibrate/calibration_config.hpp"
#include "calibrate/report.hpp"
#include "calibrate/space_mapping_config.hpp"
#include "experiments/experiment_config.hpp"

namespace aerobpm {

struct CalibrationOverrides {
  std::string start_model;     // a model file (e.g. a coarser calibration's fitted.toml) as the starting point
  std::string output;          // the output folder instead of [output] directory
  std::optional<double> initial_step;  // replaces [calibration] initial_step
  bool restart = false;        // discard the evaluation log
};

struct CalibrationJob {
  ExperimentConfig config;     // its model is the starting point
  CalibrationConfig calibration;
  CompressionSpec compression;
  MeasuredCurve measured;
  JointCurves joint;             // fitted together with `measured`; their specimens are made by the run
  std::optional<SpaceMappingConfig> space_mapping;  // a coarse model that searches (space_mapping.hpp)
  std::string start_model_text;  // the --start file, verbatim (part of the fingerprint)
  bool restart = false;
  // The files the costs depend on, with the SHA-256 of their bytes (the specimen files, the measured curve): the
  // log records them, and one that has changed is named when the log is refused.
  std::vector<LogInput> inputs;
  std::string log_path() const;  // <output>/log.csv
};

CalibrationJob read_calibration_job(const std::string& path, const CalibrationOverrides& overrides = {});
// The same for a document already in memory (read_experiment_config); `path` names it.
CalibrationJob read_calibration_job(ConfigTable root, const std::string& path, const std::string& base_dir,
                                    const CalibrationOverrides& overrides = {});

// The cost compares the curves up to the measured curve's largest strain: refuses (naming [compression]
// max_strain) a simulated test that turns back before it, whose curve would be held at its end value there.
void check_covers_curve(const ConfigTable& root, const CompressionSpec& compression, const MeasuredCurve& measured);

// A hash of everything that determines the costs of the evaluations: the config, the measured curve, the
// specimen config or the specimen files' SHA-256, the version, the start model and the initial step. A log with
// another fingerprint is not replayed.
std::string calibration_fingerprint(const CalibrationJob& job);

// A joint curve at the optimum: what it is, its Eq. 3 distance (its own units) and the fitted curve.
struct JointFit {
  std::string name, experiment, measured_curve;
  double density = 0.0, modulus_ratio = 1.0, weight = 1.0, scale = 1.0;
  CostTerms distance;
  Curve curve;
};

struct CalibrationJobResult {
  CalibrationResult result;
  std::vector<JointFit> joint;          // per [[calibration.curve]], in order
  CalibrationOutputs files;
  std::vector<Evaluation> history;      // every row of the evaluation log, replayed ones included
  std::vector<std::string> parameters;  // the names of each row's params (log_columns)
};

// Opens (or, with restart, replaces) the log, makes the specimens, calibrates and writes the outputs. Over
// several ranks (calibrate()) the root alone locks the folder, writes the log and the outputs.
CalibrationJobResult run_calibration_job(const CalibrationJob& job, const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
