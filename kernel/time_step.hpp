#pragma once
// The stable time step, from the stiffest interactions present now.
//
// Leapfrog is stable for dt < 2 / omega_max. omega_max^2 is bounded by the largest element eigenvalue when each
// particle's mass and inertia are split evenly among its active interactions (Irons' element bound). For a bond
// the element eigenvalue is the largest of its decoupled modes:
//   axial      ratio * k_n * (1/m_i' + 1/m_j')          ratio = 1 intact, max(1,|beta|) softening, alpha collapsed
//   shear+bend k_t (1/m_i' + 1/m_j' + (L/2)^2 (1/I_i' + 1/I_j')) + k_b (1/I_i' + 1/I_j')
//   torsion    k_tw (1/I_i' + 1/I_j')
// and for a contact its current Hertz stiffness k_n = 2 E* a and Mindlin k_t = 8 G* a (levers = radii).
// dt = safety * 2 / sqrt(max eigenvalue), and while contacts are active also <= rayleigh_fraction * Rayleigh time.
#include <array>
#include <string>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/scene.hpp"

namespace aerobpm {

struct TimeStepEstimate {
  double dt = 0.0;              // the step to use (safety applied)
  double bound = 0.0;           // 2 / sqrt(max eigenvalue), before the safety factor
  double rayleigh = 0.0;        // smallest Rayleigh time (0 when contacts are off)
  std::string limited_by;       // which interaction sets it, for logs
  std::vector<double> axial_weight;  // per bond 1/m_i' + 1/m_j', for updates when a bond changes state
};

struct ContactState {
  const PairList* pairs = nullptr;
  const ContactSlots* pair_slots = nullptr;
  const WallPairList* wall_pairs = nullptr;
  const ContactSlots* wall_slots = nullptr;
};

// status_ratio[s] = the law's stiffness ratio for BondStatus s.
TimeStepEstimate estimate_time_step(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                                    const ContactState& contacts);

// The Rayleigh time of one sphere: pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double mass, double youngs_modulus, double poisson);

}  // namespace aerobpm
