#pragma once
// The tables every experiment config shares, read once for every command that runs experiments:
//   [specimen]        where the specimens come from (specimen_source.hpp)
//   [model], [solver] the material and the scene settings (model.hpp), or the material from a model file
//   [output]          directory (default results/<config name>), measured_curve (optional, for figures and costs)
// Each command reads its own table (e.g. [compression]) from `root` and then calls root.finish(), which refuses
// keys nobody read.
#include <string>

#include "experiments/model.hpp"
#include "experiments/specimen_source.hpp"
#include "io/config.hpp"

namespace aerobpm {

struct OutputSpec {
  std::string directory;       // results folder
  std::string measured_curve;  // optional CSV for the figure (and the cost, where a command reports one)
};

// What a command line may override in a config.
struct ExperimentOverrides {
  std::string model_file;  // a model file (fitted.toml) whose material replaces the config's (model_file.hpp)
  std::string output;      // the output folder instead of [output] directory
};

struct ExperimentConfig {
  ConfigTable root;
  std::string path, base_dir;  // the config file and its folder (relative paths in it are resolved against it)
  SpecimenSource specimens;
  ModelSpec model;
  OutputSpec output;
};

ExperimentConfig read_experiment_config(const std::string& path, const ExperimentOverrides& overrides = {});
// The same for a document already in memory (the Python module's dicts): `path` names it (the default output
// folder is results/<its stem>), base_dir is the folder its relative paths are resolved against.
ExperimentConfig read_experiment_config(ConfigTable root, const std::string& path, const std::string& base_dir,
                                        const ExperimentOverrides& overrides = {});

// [output] of root; `override_dir` (from -o) wins over its directory.
OutputSpec read_output_spec(const ConfigTable& root, const std::string& base_dir, const std::string& config_path,
                            const std::string& override_dir);

}  // namespace aerobpm
