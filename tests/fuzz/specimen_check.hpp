#pragma once
// What a specimen accepted by load_specimen must be: as many rows in every particle and bond column, bond ends
// that are particles. Shared by the two specimen harnesses.
#include <cstddef>

#include "specimen/specimen.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace aerobpm::fuzz {

inline void check_specimen(const Specimen& s) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  for (std::size_t len : {p.velocity.size(), p.angular_velocity.size(), p.radius.size(), p.mass.size(),
                          p.inertia.size(), p.youngs_modulus.size(), p.poisson.size(), p.prescribed.size(),
                          p.force.size(), p.moment.size()})
    check(len == n, "particle columns of different lengths");
  const Bonds& b = s.bonds;
  for (std::size_t len : {b.second.size(), b.length0.size(), b.radius.size(), b.youngs_modulus.size(),
                          b.poisson.size(), b.status.size(), b.max_compression.size(), b.tangential_force.size(),
                          b.bending_moment.size(), b.torsion_moment.size()})
    check(len == b.size(), "bond columns of different lengths");
  for (std::size_t k = 0; k < b.size(); ++k)
    check(b.first[k] < b.second[k] && b.second[k] < n, "a bond joins particles that do not exist");
  check(s.stats.particles == n && s.stats.bonds == b.size(), "the statistics count other particles or bonds");
}

}  // namespace aerobpm::fuzz
