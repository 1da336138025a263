#include "experiments/model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "kernel/specimen/material.hpp"

namespace aerobpm {

namespace {
constexpr ParamSpec kModelParams[] = {
    {"bond_youngs_modulus_MPa", 1e6, 100.0, 1e-6, 1e6, "Young's modulus E_b of the bonds"},
    {"particle_youngs_ratio", 1.0, 1.0, 1e-6, 1e6, "particle Young's modulus / E_b (scaled together)"},
    {"poisson_ratio", 1.0, 0.2, 0.0, 0.499, "Poisson ratio of bonds and particles (Table 1: 0.2)"},
    {"particle_density_kg_m3", 1.0, 147.0, 1e-3, 1e5, "density of the primary particles"},
    {"break_strain", 1.0, 0.05, 1e-9, 10.0, "tensile break strain of bonds (with effects.tensile_breakage)"},
};
constexpr ParamSpec kSolverParams[] = {
    {"time_step_safety", 1.0, 0.8, 1e-3, 10.0, "fraction of the stable time step bound used"},
    {"time_step_interval", 1.0, 100, 1, 1e9, "steps between full time-step estimates"},
    {"rayleigh_fraction", 1.0, 0.3, 1e-3, 10.0, "cap dt at this fraction of the Rayleigh time (contacts)"},
    {"skin_ratio", 1.0, 0.15, 0.0, 10.0, "Verlet skin / smallest particle radius"},
    {"local_damping", 1.0, 0.7, 0.0, 0.99, "Cundall local damping coefficient (effects.damping)"},
};
}  // namespace

Effects ModelSpec::quasi_static_effects() {
  Effects e;
  e.particle_contacts = e.wall_contacts = e.rolling_resistance = true;
  e.tensile_breakage = e.gravity = false;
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
  const std::string law = t.string("bond_law", AerogelLaw::name);
  try {
    m.bond_law = default_bond_law(law);
  } catch (const std::invalid_argument& e) {
    t.fail("bond_law", e.what());
  }
  m.bond_law.values = t.table(bond_law_info(m.bond_law.kind).name).params(bond_law_info(m.bond_law.kind).params);
  m.bond_youngs = t.param(kModelParams[0]);
  m.particle_youngs_ratio = t.param(kModelParams[1]);
  m.poisson = t.param(kModelParams[2]);
  m.particle_density = t.param(kModelParams[3]);
  m.break_strain = t.param(kModelParams[4]);
  m.contact = ContactLaw::from(t.table("contact").params(ContactLaw::params));
  const ConfigTable fx = t.table("effects");
  m.effects.particle_contacts = fx.boolean("particle_contacts", m.effects.particle_contacts);
  m.effects.wall_contacts = fx.boolean("wall_contacts", m.effects.wall_contacts);
  m.effects.rolling_resistance = fx.boolean("rolling_resistance", m.effects.rolling_resistance);
  m.effects.tensile_breakage = fx.boolean("tensile_breakage", m.effects.tensile_breakage);
  m.effects.gravity = fx.boolean("gravity", m.effects.gravity);
  m.effects.damping = fx.boolean("damping", m.effects.damping);
  const ConfigTable s = root.table("solver");
  m.solver.time_step_safety = s.param(kSolverParams[0]);
  m.solver.time_step_interval = static_cast<int>(s.param(kSolverParams[1]));
  m.solver.rayleigh_fraction = s.param(kSolverParams[2]);
  m.solver.skin_ratio = s.param(kSolverParams[3]);
  m.solver.local_damping = s.param(kSolverParams[4]);
  return m;
}

std::string describe_model_keys() {
  std::string out = "[model]\n" + describe(kModelParams) +
                    "| `bond_law` | aerogel | aerogel, aerogel_stress_yield, linear_elastic | normal law of the bonds |\n";
  for (const auto& law : bond_laws())
    if (!law.params.empty()) out += fmt::format("\n[model.{}]\n{}", law.name, describe(law.params));
  out += "\n[model.contact]\n" + describe(ContactLaw::params);
  out += "\n[model.effects]: particle_contacts, wall_contacts, rolling_resistance, damping (true), "
         "tensile_breakage, gravity (false)\n";
  out += "\n[solver]\n" + describe(kSolverParams);
  return out;
}

SpecimenMaterial ModelSpec::material() const {
  SpecimenMaterial mat;
  mat.particle_density = particle_density;
  mat.particle_youngs = particle_youngs();
  mat.particle_poisson = poisson;
  mat.bond_youngs = bond_youngs;
  mat.bond_poisson = poisson;
  return mat;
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
