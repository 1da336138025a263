#pragma once
// The stable time step, from the stiffest interactions present now.
//
// Leapfrog is stable for dt < 2 / omega_max. omega_max^2 is bounded by the largest element eigenvalue when each
// particle's mass and inertia are split among its active interactions, the shares summing to the whole (Irons'
// element bound). Each particle's mass is shared in proportion to the interactions' translational weights, its
// inertia in proportion to their rotational weights, so a stiff interaction among soft ones gets most of the
// mass it moves (an even split would give it 1/degree whatever the others' stiffness):
//   bond      t = max(ratio k_n, k_t), r = max(k_t (L/2)^2 + k_b, k_tw)
//             ratio = 1 intact, max(1,|beta|) softening, alpha collapsed
//   contact   t = max(k_n, k_t), r = k_t R^2 at each end (R = the sphere's radius, the lever)
// With a_i = T_i / m_i and b_i = R_i / I_i (T_i, R_i the sums of t and r over i's interactions), the element
// eigenvalue of a bond is the largest of its decoupled modes:
//   axial      ratio k_n / t (a_i + a_j)
//   shear+bend k_t / t (a_i + a_j) + (k_t (L/2)^2 + k_b) / r (b_i + b_j)
//   torsion    k_tw / r (b_i + b_j)
// and of a contact (current Hertz k_n = 2 E* a, Mindlin k_t = 8 G* a): normal k_n / t (a_i + a_j), tangential
// k_t / t (a_i + a_j) + b_i + b_j. With equal interactions this is the even split (docs/kernel.md).
// dt = safety * 2 / sqrt(max eigenvalue), and while contacts are active also <= rayleigh_fraction * Rayleigh time.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/scene.hpp"

namespace aerobpm {

struct ContactState {
  const PairList* pairs = nullptr;
  const ContactSlots* pair_slots = nullptr;
  const WallPairList* wall_pairs = nullptr;
  const ContactSlots* wall_slots = nullptr;
};

// The mass split of the element bound: per particle a_i = T_i / m_i and b_i = R_i / I_i.
struct MassSplit {
  std::vector<double> translational, rotational;
};

// Element eigenvalues under a split (status_ratio[s] = the law's stiffness ratio for BondStatus s).
class ElementBound {
 public:
  ElementBound(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio)
      : s_(scene), k_(k), ratio_(status_ratio) {}

  // The split of the current state: every unbroken bond, every touching pair and wall contact.
  MassSplit split(const ContactState& c) const;
  // Weights of bond q in status s (0 when broken).
  double bond_translational(std::size_t q, BondStatus s) const;
  double bond_rotational(std::size_t q, BondStatus s) const;

  // Largest eigenvalue of bond q in its current status; mode names the mode that gives it.
  double bond(const MassSplit& m, std::size_t q, const char** mode = nullptr) const;
  double pair(const MassSplit& m, const PairList& pairs, double kn, std::size_t k, const char** mode = nullptr) const;
  double wall(const MassSplit& m, const WallPairList& walls, double kn, std::size_t k,
              const char** mode = nullptr) const;

 private:
  const Scene& s_;
  const BondStiffness& k_;
  std::array<double, 3> ratio_;
};

struct TimeStepEstimate {
  double dt = 0.0;              // the step to use (safety applied)
  double bound = 0.0;           // 2 / sqrt(max eigenvalue), before the safety factor
  double rayleigh = 0.0;        // smallest Rayleigh time (0 when contacts are off)
  std::string limited_by;       // which interaction sets it, for logs
  MassSplit split;              // of the estimate, for updates when a bond changes state
};

TimeStepEstimate estimate_time_step(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                                    const ContactState& contacts);

// The Rayleigh time of one sphere: pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double mass, double youngs_modulus, double poisson);

}  // namespace aerobpm
