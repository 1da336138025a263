#pragma once
// Energy bookkeeping: kinetic energy and the elastic energy stored in every bond mode and contact.
#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/scene.hpp"

namespace aerobpm {

struct Energy {
  double translational = 0.0, rotational = 0.0;
  double bond_normal = 0.0, bond_shear = 0.0, bond_bending = 0.0, bond_torsion = 0.0;
  double contact_normal = 0.0, contact_tangential = 0.0;
  double kinetic() const { return translational + rotational; }
  double elastic() const {
    return bond_normal + bond_shear + bond_bending + bond_torsion + contact_normal + contact_tangential;
  }
  double total() const { return kinetic() + elastic(); }
};

// Summed in index order, so the result does not depend on the thread count.
Energy kinetic_energy(const Particles& p);
Energy bond_energy(const Scene& s, const BondStiffness& k);
Energy contact_energy(const Scene& s, const PairList& pairs, const std::vector<Vec3>& pair_springs,
                      const WallPairList& wall_pairs, const std::vector<Vec3>& wall_springs);

}  // namespace aerobpm
