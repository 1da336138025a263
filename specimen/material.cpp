#include "specimen/material.hpp"

#include <fmt/format.h>

#include <numbers>
#include <stdexcept>

namespace aerobpm {

namespace {
void require_positive(double v, const char* name) {
  if (!(v > 0.0)) throw std::invalid_argument(fmt::format("specimen material: {} = {} must be > 0", name, v));
}
void require_poisson(double v, const char* name) {
  if (!(v > -1.0 && v < 0.5))
    throw std::invalid_argument(fmt::format("specimen material: {} = {} must be in (-1, 0.5)", name, v));
}
}  // namespace

void validate(const SpecimenMaterial& m) {
  require_positive(m.particle_density, "particle_density");
  require_positive(m.particle_youngs, "particle_youngs");
  require_positive(m.bond_youngs, "bond_youngs");
  require_poisson(m.particle_poisson, "particle_poisson");
  require_poisson(m.bond_poisson, "bond_poisson");
}

void apply_material(Specimen& s, const SpecimenMaterial& m) {
  validate(m);
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    p.mass[i] = m.particle_density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
    p.youngs_modulus[i] = m.particle_youngs;
    p.poisson[i] = m.particle_poisson;
  }
  Bonds& b = s.bonds;
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.youngs_modulus[k] = m.bond_youngs;
    b.poisson[k] = m.bond_poisson;
  }
  s.spec.material = m;
}

}  // namespace aerobpm
