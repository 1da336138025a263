#include "experiments/model_file.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <variant>

namespace aerobpm {

std::string model_toml(const ModelSpec& m) {
  std::string s = fmt::format("[model]\nbond_law = \"{}\"\n", bond_law_name(m.bond_law)) + to_toml(model_material_params(), m);
  std::visit([&](const auto& law) {
    if (!law.fields.empty()) s += fmt::format("\n[model.{}]\n{}", law.name, to_toml(law.fields, law));
  }, m.bond_law);
  s += "\n[model.contact]\n" + to_toml(ContactLaw::fields, m.contact);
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
  static_cast<ModelMaterial&>(m) = fitted;
  spdlog::info("model parameters from {}", model_file);
  return m;
}

}  // namespace aerobpm
