#pragma once
// The stable time step, from the stiffest interactions present now.
//
// Leapfrog is stable for dt < 2 / omega_max. omega_max^2 is bounded by the largest element eigenvalue when each
// particle's mass and inertia are split among its active interactions, the shares summing to the whole (Irons'
// element bound, valid for any such split). The inertia is split evenly; the mass in proportion to each
// interaction's axial stiffness ratio: 1 for an intact bond and a contact, max(1, |beta|) in softening reach,
// alpha for a collapsed bond. So a collapsed bond, alpha times stiffer in tension than its intact neighbours,
// gets most of the mass it moves instead of 1/degree of it, and with no collapsed bond the split is the even one
// (mass / number of interactions) of earlier versions, bit for bit. With weights w (T_i = sum of w over i's
// interactions, D_i = their number), a bond of ratio w has 1/m' = T / (w m), 1/I' = D / I at each end and modes
//   axial      w k_n (1/m_i' + 1/m_j')
//   shear+bend k_t (1/m_i' + 1/m_j' + (L/2)^2 (1/I_i' + 1/I_j')) + k_b (1/I_i' + 1/I_j')
//   torsion    k_tw (1/I_i' + 1/I_j')
// and a contact its current Hertz stiffness k_n = 2 E* a and Mindlin k_t = 8 G* a (levers = radii).
// The step is that of (1 + lambda) K under Cundall's local damping (local_damping_amplification): where one
// collapsed bond holds most of its ends' mass the element bound is nearly exact, and without the factor that
// pair's fastest mode runs at omega dt = 2 * 0.8 * sqrt(1.7) > 2 (docs/kernel.md, "Local damping and the step").
// dt = safety * that bound, and while contacts are active also <= rayleigh_fraction * Rayleigh time.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/scene.hpp"

namespace aerobpm {

// The split of the element bound: per particle T_i / m_i and D_i / I_i.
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
  // Weights of bond q in status s in the split of the mass and of the inertia (0 when broken).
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
  double bound = 0.0;           // the stable step before the safety factor
  double eigenvalue = 0.0;      // the element bound on the largest eigenvalue of M^-1 K (raised by state changes)
  double amplification = 1.0;   // local_damping_amplification: the fastest mode's stiffness is this times K
  double rayleigh = 0.0;        // smallest Rayleigh time (0 when contacts are off)
  std::string limited_by;       // which interaction sets it, for logs
  MassSplit split;              // of the estimate, for updates when a bond changes state
};

TimeStepEstimate estimate_time_step(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                                    const ContactState& contacts);
// The same into `into`, reusing its memory (a run estimates every few hundred steps).
void estimate_time_step(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                        const ContactState& contacts, TimeStepEstimate& into);

// Leapfrog's stable step for modes with omega^2 <= eigenvalue: 2 / sqrt(eigenvalue); infinite when it is 0.
double stable_step(double eigenvalue);

// Cundall's local damping scales a force by (1 + lambda) whenever it opposes the velocity, which it always does in
// the fastest mode (its sign alternates every step): that mode's stiffness is (1 + lambda) K. 1 without it.
double local_damping_amplification(const Scene& scene);

// The Rayleigh time of one sphere: pi r sqrt(rho / G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius, double mass, double youngs_modulus, double poisson);

}  // namespace aerobpm
