#include "experiments/model_file.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

namespace aerobpm {

namespace {
// A value in the config's unit whose reading back (x_unit * to_si) gives the SI value bit for bit. The DEM run
// is chaotic: a model rounded to ten digits reproduced the calibrated cost only to 2.5 %.
std::string exact(double si, double to_si) {
  double v = si / to_si;
  for (int k = 0; k < 8 && v * to_si != si; ++k) v = std::nextafter(v, (v * to_si < si) ? HUGE_VAL : -HUGE_VAL);
  return fmt::format("{}", v);  // shortest representation that reads back as v
}
}  // namespace

std::string model_toml(const ModelSpec& m) {
  const auto& info = bond_law_info(m.bond_law.kind);
  std::string s = fmt::format(
      "[model]\nbond_law = \"{}\"\nbond_youngs_modulus_MPa = {}\nparticle_youngs_ratio = {}\n"
      "poisson_ratio = {}\nparticle_density_kg_m3 = {}\n",
      info.name, exact(m.bond_youngs, 1e6), exact(m.particle_youngs_ratio, 1.0), exact(m.poisson, 1.0),
      exact(m.particle_density, 1.0));
  if (!info.params.empty()) {
    s += fmt::format("\n[model.{}]\n", info.name);
    for (std::size_t k = 0; k < info.params.size(); ++k)
      s += fmt::format("{} = {}\n", info.params[k].key, exact(m.bond_law.values.si[k], info.params[k].to_si));
  }
  s += fmt::format("\n[model.contact]\nsliding_friction = {}\nrolling_friction = {}\nrestitution = {}\n",
                   exact(m.contact.sliding_friction, 1.0), exact(m.contact.rolling_friction, 1.0),
                   exact(m.contact.restitution, 1.0));
  return s;
}

ModelSpec with_model_file(const ModelSpec& experiment, const std::string& model_file) {
  const ConfigTable file = ConfigTable::load(model_file);
  if (!file.has("model"))
    throw ConfigError(fmt::format("{}: no [model] table: this is not a model file (e.g. the fitted.toml of "
                                  "`aerobpm calibrate`)", model_file));
  const ModelSpec fitted = read_model(file);
  file.table("model").finish();
  ModelSpec m = experiment;
  m.bond_law = fitted.bond_law;
  m.bond_youngs = fitted.bond_youngs;
  m.particle_youngs_ratio = fitted.particle_youngs_ratio;
  m.poisson = fitted.poisson;
  m.particle_density = fitted.particle_density;
  m.contact = fitted.contact;
  spdlog::info("model parameters from {}", model_file);
  return m;
}

}  // namespace aerobpm
