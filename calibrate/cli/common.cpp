#include "calibrate/cli/common.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "experiments/progress.hpp"
#include "kernel/specimen/generator.hpp"

namespace aerobpm::cli {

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

ModelSpec read_model_with_override(const ConfigTable& root, const std::string& model_file) {
  ModelSpec m = read_model(root);
  if (model_file.empty()) return m;
  const ConfigTable other = ConfigTable::load(model_file);
  const ModelSpec fitted = read_model(other);
  other.table("model").finish();
  m.bond_law = fitted.bond_law;
  m.bond_youngs = fitted.bond_youngs;
  m.particle_youngs_ratio = fitted.particle_youngs_ratio;
  m.poisson = fitted.poisson;
  m.particle_density = fitted.particle_density;
  m.contact = fitted.contact;
  spdlog::info("model parameters from {}", model_file);
  return m;
}

void log_model(const ModelSpec& m) {
  std::string params;
  for (std::size_t k = 0; k < parameter_count(m.bond_law); ++k)
    params += fmt::format(" {}={:.6g}", parameter_spec(m.bond_law, k).key,
                          parameter(m.bond_law, k) / parameter_spec(m.bond_law, k).to_si);
  spdlog::info("bond law {}:{}; E_b = {:.6g} MPa, particle E = {:.6g} MPa; effects: {}", bond_law_name(m.bond_law),
               params,
               m.bond_youngs * 1e-6, m.particle_youngs() * 1e-6, m.effects.describe());
}

std::vector<Specimen> generate_logged(const SpecimenSource& source) {
  std::vector<Specimen> s = make_specimens(source);
  for (std::size_t k = 0; k < s.size(); ++k)
    spdlog::info("specimen {} (seed {}): {} particles, {} bonds, {:.2f} bonds/particle, generated in {:.1f} s", k + 1,
                 s[k].spec.seed, s[k].stats.particles, s[k].stats.bonds, s[k].stats.bonds_per_particle,
                 s[k].stats.seconds);
  return s;
}

void log_summary(const RunSummary& s) {
  spdlog::info("run: {} particles, {} bonds; {} steps (dt {:.3g} .. {:.3g} s), {:.1f} s wall; {} bonds collapsed; "
               "kinetic/elastic energy max {:.3g} (at max strain {:.3g}); residual strain {:.4f}",
               s.particles, s.bonds, s.steps, s.dt_min, s.dt_max, s.wall_seconds, s.bonds_collapsed,
               s.max_kinetic_ratio, s.final_kinetic_ratio, s.residual_strain);
}

std::string experiment_keys_help(const std::string& experiment_keys) {
  return "Config tables and keys (units in the names):\n\n[specimen] config = \"<generator config>\", seeds = [..] "
         "(or files = [\"specimen.h5\", ..])\n[output] directory, measured_curve\n\n" +
         experiment_keys + "\n" + describe_model_keys();
}

}  // namespace aerobpm::cli
