#pragma once
// Small scenes for the kernel tests, built directly (independent of the specimen generator).
#include <cstdint>
#include <random>

#include "kernel/scene.hpp"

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
