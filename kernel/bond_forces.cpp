#include "kernel/bond_forces.hpp"

namespace aerobpm {

void BondStiffness::compute(const Bonds& b) {
  const std::size_t n = b.size();
  area.resize(n), normal.resize(n), shear.resize(n), bending.resize(n), torsion.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const BeamSection s = beam_section(b.radius[q]);
    const double e = b.youngs_modulus[q];
    const double g = e / (2.0 * (1.0 + b.poisson[q]));
    const double l0 = b.length0[q];
    area[q] = s.area;
    normal[q] = e * s.area / l0;
    shear[q] = g * s.area / l0;
    bending[q] = e * s.inertia / l0;
    torsion[q] = g * s.polar / l0;
  }
}

}  // namespace aerobpm
