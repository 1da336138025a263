#include "experiments/experiment_config.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "experiments/model_file.hpp"

namespace aerobpm {

OutputSpec read_output_spec(const ConfigTable& root, const std::string& base_dir, const std::string& config_path,
                            const std::string& override_dir) {
  const ConfigTable t = root.table("output");
  OutputSpec o;
  const std::string stem = std::filesystem::path(config_path).stem().string();
  o.directory = t.string("directory", "results/" + stem);
  if (!override_dir.empty()) o.directory = override_dir;
  if (t.has("measured_curve")) {
    o.measured_curve = resolve_path(base_dir, t.string("measured_curve"));
    if (!std::filesystem::exists(o.measured_curve))
      t.fail("measured_curve", fmt::format("file '{}' does not exist", o.measured_curve));
  }
  return o;
}

ExperimentConfig read_experiment_config(const std::string& path, const ExperimentOverrides& overrides) {
  return read_experiment_config(ConfigTable::load(path), path, folder_of(path), overrides);
}

ExperimentConfig read_experiment_config(ConfigTable root, const std::string& path, const std::string& base_dir,
                                        const ExperimentOverrides& overrides) {
  ExperimentConfig c{std::move(root), path, base_dir, {}, {}, {}};
  c.specimens = read_specimen_source(c.root, c.base_dir);
  c.model = read_model(c.root);
  if (!overrides.model_file.empty()) c.model = with_model_file(c.model, overrides.model_file);
  c.output = read_output_spec(c.root, c.base_dir, path, overrides.output);
  // Every experiment loads the specimen through walls (platform, punch, supports), so it cannot run without them.
  if (!c.model.effects.wall_contacts)
    c.root.table("model").table("effects").fail(
        "wall_contacts", "the experiments load the specimen through walls (platform, punch, supports): wall contacts "
                         "cannot be off");
  return c;
}

}  // namespace aerobpm
