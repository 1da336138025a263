#pragma once
// Pieces every experiment command shares: the [output] table, the model override, logging of the model, the
// specimens and the run summaries, and the key reference of --help.
#include <string>
#include <vector>

#include "experiments/compression.hpp"
#include "experiments/model.hpp"
#include "experiments/specimen_source.hpp"
#include "kernel/io/config.hpp"

namespace aerobpm::cli {

struct OutputSpec {
  std::string directory;       // results folder
  std::string measured_curve;  // optional CSV for the figure (and the cost, where a command reports one)
};

// [output] directory (default results/<config name>), measured_curve; `override_dir` (from -o) wins.
OutputSpec read_output_spec(const ConfigTable& root, const std::string& base_dir, const std::string& config_path,
                            const std::string& override_dir);
// [model] and [solver] from the config, or [model] from model_file when given (strictly checked there too).
ModelSpec read_model_with_override(const ConfigTable& root, const std::string& model_file);
void log_model(const ModelSpec& m);
std::vector<Specimen> generate_logged(const SpecimenSource& source);
void log_summary(const RunSummary& s);
std::string experiment_keys_help(const std::string& experiment_keys);

}  // namespace aerobpm::cli
