#pragma once
// The force passes of kernel/bond_forces.hpp and kernel/contact_forces.hpp one bond / one pair at a time: the plain
// reading of the algorithm, against which the pack loops are tested bit for bit (test_determinism.cpp).
#include <cstdint>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"

namespace aerobpm {

// compute_bond_forces, one bond at a time.
template <class Law, bool Breakage>
BondPassResult compute_bond_forces_one_by_one(const Law& law, Bonds& bonds, const BondStiffness& k,
                                              const Particles& p, double dt, double break_strain,
                                              const double* axial_weight, BondSlots& out) {
  using detail::V3, detail::load, detail::store;
  std::uint32_t changes = 0;
  double max_eig = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    BondStatus status = bonds.status[b];
    if (status == BondStatus::broken) {
      detail::clear_slot(out, b);
      continue;
    }
    const std::uint32_t i = bonds.first[b], j = bonds.second[b];
    const detail::BondMotion<double> m(load(p.position[j]) - load(p.position[i]),
                                       dt * (load(p.velocity[j]) - load(p.velocity[i])), load(p.angular_velocity[i]),
                                       load(p.angular_velocity[j]), load(bonds.tangential_force[b]),
                                       load(bonds.bending_moment[b]), bonds.length0[b], dt);
    double c_max = bonds.max_compression[b];
    const double sigma = detail::law_step<Law, Breakage>(law, m.c, bonds.youngs_modulus[b], break_strain,
                                                         k.normal[b], axial_weight, b, status, c_max, changes, max_eig);
    if (status == BondStatus::broken) {
      detail::break_bond(bonds, out, b);
      continue;
    }
    bonds.status[b] = status;
    bonds.max_compression[b] = c_max;
    const detail::BeamUpdate<double> u(m, sigma, k.area[b], k.shear[b], k.bending[b], k.torsion[b],
                                       bonds.torsion_moment[b], dt);
    store(u.ft, bonds.tangential_force[b]);
    store(u.mb, bonds.bending_moment[b]);
    bonds.torsion_moment[b] = u.mt;
    store(u.force, out.force[b]);
    store(u.moment_first, out.moment_first[b]);
    store(u.moment_second, out.moment_second[b]);
  }
  return {changes, max_eig};
}

// compute_pair_forces, one pair at a time. Candidates that do not touch write zeros and forget their history.
template <bool Rolling>
void compute_pair_forces_one_by_one(const ContactLaw& law, const PairList& pairs, const PairConstants& pc,
                                    const Particles& p, double dt, std::vector<Vec3>& spring, ContactSlots& out) {
  using detail::load, detail::store;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::uint32_t i = pairs.first[k], j = pairs.second[k];
    const ContactPair<double> constants{{}, 0.0, pc.radius[k], pc.mass[k], pc.e_star[k], pc.g_star[k]};
    const detail::PairUpdate<double> u(law, load(p.position[i]), load(p.position[j]), p.radius[i], p.radius[j],
                                       load(p.velocity[i]), load(p.velocity[j]), load(p.angular_velocity[i]),
                                       load(p.angular_velocity[j]), constants, pc.inertia[k], load(spring[k]), dt,
                                       std::bool_constant<Rolling>{});
    if (!u.touch) {
      detail::clear_pair_slot(out, spring, k);
      continue;
    }
    store(u.force, out.force[k]), store(u.moment_first, out.moment_first[k]);
    store(u.moment_second, out.moment_second[k]), store(u.spring, spring[k]);
    out.stiffness[k] = u.stiffness;
  }
}

}  // namespace aerobpm
