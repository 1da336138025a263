#include "kernel/energy.hpp"

#include <cmath>

namespace aerobpm {

Energy kinetic_energy(const Particles& p) {
  Energy e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    e.rotational += 0.5 * p.inertia[i] * p.angular_velocity[i].squaredNorm();
  }
  return e;
}

Energy bond_energy(const Scene& s, const BondStiffness& k) {
  const Bonds& b = s.bonds;
  const Particles& p = s.particles;
  Energy e;
  std::visit([&](auto law) {
    using Law = decltype(law);
    for (std::size_t q = 0; q < b.size(); ++q) {
      if (b.status[q] == BondStatus::broken) continue;
      const double len = (p.position[b.second[q]] - p.position[b.first[q]]).norm();
      const double c = (b.length0[q] - len) / b.length0[q];
      e.bond_normal += k.area[q] * b.length0[q] *
                       Law::energy(law, c, b.youngs_modulus[q], b.status[q], b.max_compression[q]);
      e.bond_shear += 0.5 * b.tangential_force[q].squaredNorm() / k.shear[q];
      e.bond_bending += 0.5 * b.bending_moment[q].squaredNorm() / k.bending[q];
      e.bond_torsion += 0.5 * b.torsion_moment[q] * b.torsion_moment[q] / k.torsion[q];
    }
  }, s.bond_law);
  return e;
}

namespace {
// Hertz: U = (8/15) E* sqrt(R*) delta^(5/2); Mindlin spring: U = k_t |xi|^2 / 2 with k_t = 8 G* a.
void add_contact(Energy& e, double e_star, double g_star, double radius, double overlap, const Vec3& spring) {
  const double a = std::sqrt(radius * overlap);
  e.contact_normal += 8.0 / 15.0 * e_star * a * overlap * overlap;
  e.contact_tangential += 0.5 * 8.0 * g_star * a * spring.squaredNorm();
}
}  // namespace

Energy contact_energy(const Scene& s, const PairList& pairs, const std::vector<Vec3>& pair_springs,
                      const WallPairList& wall_pairs, const std::vector<Vec3>& wall_springs) {
  const Particles& p = s.particles;
  Energy e;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const std::uint32_t i = pairs.first[q], j = pairs.second[q];
    const double overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
    if (overlap <= 0.0) continue;
    add_contact(e, effective_youngs(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]),
                effective_shear(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]),
                p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]), overlap, pair_springs[q]);
  }
  for (std::size_t q = 0; q < wall_pairs.size(); ++q) {
    const std::uint32_t i = wall_pairs.particle[q];
    const Wall& w = s.walls[wall_pairs.wall[q]];
    const WallGeometry g = wall_geometry(w, p.position[i]);
    const double overlap = p.radius[i] - g.distance;
    if (overlap <= 0.0) continue;
    add_contact(e, effective_youngs(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson),
                effective_shear(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson),
                wall_contact_radius(g, p.radius[i]), overlap, wall_springs[q]);
  }
  return e;
}

}  // namespace aerobpm
