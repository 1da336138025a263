#pragma once
// Small scenes for the kernel tests, built directly (independent of the specimen generator).
#include <cstdint>
#include <random>

#include "kernel/scene.hpp"
#include "kernel/simulation.hpp"

namespace aerobpm::test {

// Paper-like material: r = 152.5 um spheres of an aerogel-like density, 100 MPa bonds of radius 122.5 um.
struct TestMaterial {
  double radius = 152.5e-6, density = 147.0, particle_e = 100e6, bond_e = 100e6, poisson = 0.2;
  double bond_radius = 122.5e-6;
};

// Two particles on the x axis joined by one bond of length l0.
inline Scene bonded_pair(double l0 = 370e-6, const TestMaterial& m = {}) {
  Scene s;
  s.particles.add(Vec3::Zero(), m.radius, m.density, m.particle_e, m.poisson);
  s.particles.add(Vec3(l0, 0, 0), m.radius, m.density, m.particle_e, m.poisson);
  s.bonds.add(0, 1, l0, m.bond_radius, m.bond_e, m.poisson);
  s.effects.particle_contacts = s.effects.wall_contacts = false;
  return s;
}

// A jittered simple-cubic block of particles, bonded to every neighbour closer than cutoff * spacing.
inline Scene bonded_block(int nx, int ny, int nz, std::uint64_t seed, double jitter = 0.08, double cutoff = 1.5,
                          const TestMaterial& m = {}) {
  Scene s;
  const double a = 370e-6;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * a, jitter * a);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        s.particles.add(Vec3(x * a + u(rng), y * a + u(rng), z * a + u(rng)), m.radius, m.density, m.particle_e,
                        m.poisson);
  const auto& p = s.particles.position;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double d = (p[j] - p[i]).norm();
      if (d < cutoff * a) s.bonds.add(i, j, d, m.bond_radius, m.bond_e, m.poisson);
    }
  return s;
}

// A bonded_block (spacing 370 um) squeezed between its layers: the top one (z above 2.5 spacings) prescribed
// moving down at `speed`, the bottom one (z below half a spacing) held.
inline void squeeze_between_layers(Scene& s, double speed) {
  const double a = 370e-6;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double z = s.particles.position[i].z();
    if (z > 2.5 * a) s.particles.prescribed[i] = 1, s.particles.velocity[i] = Vec3(0, 0, -speed);
    if (z < 0.5 * a) s.particles.prescribed[i] = 1;
  }
}

// The scene with its bonds only: no contacts of any kind, the default effects otherwise.
inline Scene bonds_only(Scene s) {
  s.effects = Effects{};
  s.effects.particle_contacts = s.effects.wall_contacts = s.effects.rolling_resistance = false;
  return s;
}

// The time-step tests' squeeze: the 4 x 4 x 4 block of bonds only (the paper's law with alpha = 60, damping on)
// squeezed between its layers at 1 m/s, with no full estimate after the first, so that between collapses only the
// updates on state changes move the step.
inline Scene squeezed_block() {
  Scene s = bonds_only(bonded_block(4, 4, 4, 9));
  s.bond_law = AerogelLaw{0.0352, -0.3, 60.0};
  s.solver.time_step_interval = 1000000;
  s.effects.damping = true;
  squeeze_between_layers(s, 1.0);
  return s;
}

// Steps sim until `count` bonds have collapsed (at most max_steps steps), calling check(sim) after every step in
// which more of them collapsed; returns how many times it did.
template <class Check>
std::size_t for_each_collapse(Simulation& sim, std::size_t count, std::uint64_t max_steps, Check check) {
  std::size_t calls = 0, collapsed = 0;
  while (sim.count_bonds(BondStatus::collapsed) < count && sim.step_count() < max_steps) {
    sim.step();
    const std::size_t now = sim.count_bonds(BondStatus::collapsed);
    if (now == collapsed) continue;
    collapsed = now;
    check(sim);
    ++calls;
  }
  return calls;
}

// Gives every particle a random velocity and spin of the given magnitude scale.
inline void shake(Scene& s, double speed, double spin, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.velocity[i] = speed * Vec3(u(rng), u(rng), u(rng));
    s.particles.angular_velocity[i] = spin * Vec3(u(rng), u(rng), u(rng));
  }
}

inline double relative_error(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

}  // namespace aerobpm::test
