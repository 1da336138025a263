#include "experiments/model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <limits>

#include "specimen/material.hpp"
#include "specimen/specimen_config.hpp"

namespace aerobpm {

namespace {
// The numbers of the material (ModelMaterial): what a model file (fitted.toml) carries and replaces.
constexpr std::array<Field<ModelSpec>, 4> kMaterial{{
    {kBondYoungsKey, &ModelSpec::bond_youngs},
    {{"particle_youngs_ratio", 1.0, 1e-6, 1e6, "particle Young's modulus / E_b (scaled together)"},
     &ModelSpec::particle_youngs_ratio},
    {{"poisson_ratio", 1.0, 0.0, 0.499, "Poisson ratio of bonds and particles (Table 1: 0.2)"}, &ModelSpec::poisson},
    {kParticleDensityKey, &ModelSpec::particle_density},
}};
// The rest of [model]: settings of the experiment's scene, kept when a model file replaces the material.
constexpr std::array<Field<ModelSpec>, 1> kScene{{
    {{"break_strain", 1.0, 1e-9, 10.0, "tensile break strain of bonds (with effects.tensile_breakage)"},
     &ModelSpec::break_strain},
}};

// `bond_law` names the law; its coefficients come from the table [model.<law name>].
BondLaw read_bond_law(const ConfigTable& t) {
  BondLaw law;
  try {
    law = bond_law_named(t.string("bond_law", bond_law_name(law)));
  } catch (const std::invalid_argument& e) {
    t.fail("bond_law", e.what());
  }
  std::visit([&](auto& l) { t.table(l.name).read(l.fields, l); }, law);
  return law;
}

ContactLaw read_contact_law(const ConfigTable& t) {
  ContactLaw c;
  t.read(ContactLaw::fields, c);
  c.damping = hertz_damping_for_restitution(c.restitution);
  return c;
}
}  // namespace

Fields<ModelSpec> model_material_params() { return kMaterial; }
Fields<ModelSpec> model_scene_params() { return kScene; }

Effects ModelSpec::quasi_static_effects() {
  Effects e;  // contacts and rolling resistance on, breakage and gravity off
  e.damping = true;
  return e;
}

ModelSpec ModelSpec::scaled(double lambda) const {
  ModelSpec m = *this;
  m.bond_youngs *= lambda;  // the particle modulus follows through particle_youngs_ratio
  return m;
}

ModelSpec read_model(const ConfigTable& root) {
  ModelSpec m;
  const ConfigTable t = root.table("model");
  m.bond_law = read_bond_law(t);
  t.read(kMaterial, m);
  t.read(kScene, m);
  m.contact = read_contact_law(t.table("contact"));
  t.table("effects").read(Effects::fields, m.effects);
  root.table("solver").read(SolverSettings::fields, m.solver);
  return m;
}

std::string describe_model_keys() {
  const ModelSpec defaults;
  std::vector<KeyRow> model = key_rows(kMaterial, defaults);
  for (auto& row : key_rows(kScene, defaults)) model.push_back(row);
  model.push_back({"`bond_law`", std::string(bond_law_name(defaults.bond_law)),
                   fmt::format("{}", fmt::join(bond_law_names(), ", ")), "normal law of the bonds"});
  std::string out = "[model]\n" + key_table(model);
  for_each_bond_law([&](auto law) {
    if (!law.fields.empty()) out += fmt::format("\n[model.{}]\n{}", law.name, describe(law.fields, law));
  });
  out += "\n[model.contact]\n" + describe(ContactLaw::fields, defaults.contact);
  out += "\n[model.effects]\n" + describe(Effects::fields, defaults.effects);
  out += "\n[solver]\n" + describe(SolverSettings::fields, defaults.solver);
  return out;
}

SpecimenMaterial ModelSpec::material() const {
  return {.particle_density = particle_density,
          .particle_youngs = particle_youngs(),
          .particle_poisson = poisson,
          .bond_youngs = bond_youngs,
          .bond_poisson = poisson};
}

Scene make_scene(const Specimen& specimen, const ModelSpec& m) {
  Specimen copy = specimen;
  apply_material(copy, m.material());
  Scene s;
  s.particles = std::move(copy.particles);
  s.bonds = std::move(copy.bonds);
  s.bond_law = m.bond_law;
  s.contact_law = m.contact;
  s.effects = m.effects;
  s.break_strain = m.effects.tensile_breakage ? m.break_strain : std::numeric_limits<double>::infinity();
  s.solver = m.solver;
  return s;
}

}  // namespace aerobpm
