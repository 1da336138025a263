#pragma once
// A second rigorous bound on the largest eigenvalue of M^-1 K, from the assembled stiffness instead of one
// element at a time (docs/kernel.md, "Time step"). For any weights z > 0 over the degrees of freedom,
//   lambda_max(M^-1 K) <= rho(M^-1 |K|) <= max_r (|K| z)_r / (m_r z_r)
// (the spectral radius of a matrix is at most that of its entrywise absolute value, and Collatz-Wielandt for the
// nonnegative M^-1 |K|). With z_r = 1 / sqrt(m_r) this is Gershgorin's row-sum bound of M^-1/2 K M^-1/2; each
// power step z <- M^-1 |K| z can only lower it, towards rho(M^-1 |K|).
//
// What it sees that the element bound does not: the element bound lets every interaction move only its share of
// each end's mass, as if all of a particle's stiff bonds pulled along one line. A particle held by n collapsed bonds
// in spread directions has a largest eigenvalue near (n/3 + 1) alpha k / m, which the element bound puts at
// ~2n alpha k / m late in a compression; the rows see the directions (a 3x3 block sum n n^T has eigenvalues n/3,
// not n), and the power steps spread a stiff spot over its softer neighbours. So close to the limit, the step has
// to carry the damping too (the element bound's slack did): see time_step.hpp. An option, not the default: with all
// of the damping in its step it needs more steps than the element bound (docs/performance.md).
//
// |K| is bounded by the per-particle 6x6 diagonal blocks summed with their signs (where the couplings of one
// particle cancel) plus the absolute 6x6 coupling of every interaction (a bond and a contact on the same pair count
// twice: still a bound). The stiffnesses are those of the element bound: material, not geometric (stress) terms.
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "kernel/bond_forces.hpp"
#include "kernel/contact_forces.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/scene.hpp"

namespace aerobpm {

// Six degrees of freedom per particle: translation x, y, z, then rotation x, y, z.
inline constexpr std::size_t kDofs = 6;

// The linearised stiffness of the current state as per-particle diagonal blocks and one coupling per interaction.
class AssembledStiffness {
 public:
  AssembledStiffness() = default;
  AssembledStiffness(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                     const ContactState& contacts) {
    assemble(scene, k, status_ratio, contacts);
  }
  // Refills this object from the state, reusing its memory (no allocation when the sizes do not grow).
  void assemble(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                const ContactState& contacts);
  // The same for the contacts' viscous dampers instead (c = eta sqrt(k m*) normal and tangential, the
  // stiffness's kinematics): C, whose largest eigenvalue of M^-1 C enters the damped step.
  void assemble_damping(const Scene& scene, const ContactState& contacts);
  // y = K z, or y = (the bound on) |K| z when `absolute`; z and y have kDofs entries per particle.
  void multiply(std::span<const double> z, std::span<double> y, bool absolute) const;
  std::size_t dofs() const { return kDofs * diagonal_.size(); }

  // The modes of one interaction between particles i and j, in terms of their generalised displacements: axial
  // (u_j - u_i) . n; shear P (u_j - u_i) + n x (h_i theta_i + h_j theta_j) at the point where the shear acts
  // (levers h: half the bond length, a contact's radii); bending P (theta_j - theta_i); torsion
  // (theta_j - theta_i) . n; with P = I - n n^T. Each mode adds stiffness * g g^T to K.
  struct Coupling {
    std::uint32_t i, j;
    Vec3 n;  // unit, from i towards j (a wall contact, j = i: towards the contact point)
    double axial, shear, bending, torsion, lever_i, lever_j;
  };
  // A symmetric 3x3 matrix S + iso I, S stored as xx, yy, zz, xy, xz, yz.
  struct Symmetric {
    std::array<double, 6> s{};
    double iso = 0.0;
  };
  // A particle's diagonal block as every interaction adds to it (the end looking along e with lever h):
  //   uu = sum (axial - shear) e e^T + (sum shear) I,   u-theta = -[v]x = -(theta-u),   v = sum shear h e,
  //   theta-theta = sum (torsion - shear h^2 - bending) e e^T + (sum shear h^2 + bending) I.
  struct Diagonal {
    Symmetric uu, tt;
    Vec3 v = Vec3::Zero();
  };

 private:
  void add_end(const Coupling& c, const Vec3& e, double lever, Diagonal& d) const;
  void reset(std::size_t particles, std::size_t couplings);
  void couple(const Coupling& c);  // adds both ends' blocks and the coupling (a wall contact, j = i: its own)

  std::vector<Diagonal> diagonal_;
  std::vector<Coupling> couplings_;  // bonds and pairs (walls only enter the diagonal)
};

// The largest stable step of central differences for modes with omega^2 <= eigenvalue and damping rate
// 2 zeta omega <= damping: each mode needs omega^2 dt^2 + 2 (2 zeta omega) dt <= 4, i.e. dt <= (2 / omega)
// (sqrt(1 + zeta^2) - zeta); 2 / sqrt(eigenvalue) without damping. Infinite when eigenvalue is 0.
double damped_step_bound(double eigenvalue, double damping);

// Cundall's local damping scales a force by (1 + lambda) whenever it opposes the velocity, which it always does in
// the fastest mode (its sign alternates every step): that mode's stiffness is (1 + lambda) K. 1 without it.
double local_damping_amplification(const Scene& scene);

// The bound for one choice of weights: z, (|K| z)_r (raised by later state changes), (|C| z)_r for the contacts'
// viscous dampers C (empty without damping), and what they give. Row by row, with k_r = (|K| z)_r / (m_r z_r)
// and c_r = (|C| z)_r / (m_r z_r): max_r k_r bounds the largest eigenvalue of M^-1 K, and since
// lambda_max(M^-1 (dt^2 K + 2 dt C)) <= max_r (dt^2 k_r + 2 dt c_r), every mode's damped step condition holds for
// dt <= min_r damped_step_bound(k_r, c_r): the stiff rows (collapsed bonds) and the damped ones (contacts) need not
// be the same.
struct RowWeights {
  std::vector<double> weight, row, damping;
  double eigenvalue = 0.0;  // max_r k_r
  double step = std::numeric_limits<double>::infinity();  // min_r damped_step_bound(k_r, c_r)
  std::size_t worst = 0;    // the row that gives the step
};

// Two weightings of one state: Gershgorin's (z = M^-1/2 1) and the one refined by the power steps. The refined
// one is lower when made, but its weights fit the state they were made for: when bonds collapse afterwards, the
// rows of their ends rise in proportion to the neighbours' weights, and Gershgorin's uniform weights rise less.
// Both stay rigorous; the bound is the one with the larger step.
struct RowSumBound {
  std::vector<double> mass;  // m_r: the mass (translation) or moment of inertia (rotation) of the row's particle
  RowWeights gershgorin, refined;  // refined is empty with no power step
  double eigenvalue = std::numeric_limits<double>::infinity();  // the smaller of the two
  double step = std::numeric_limits<double>::infinity();        // the larger of the two
  std::size_t worst = 0;
  double damping_rate = 0.0;  // max_r c_r of Gershgorin's weights: bounds the largest eigenvalue of M^-1 C
  double amplification = 1.0;  // local_damping_amplification of the scene, applied to k_r in the steps
  bool empty() const { return mass.empty(); }
};

// The bound of the current state after `power_steps` refinements of z (0: Gershgorin's rows alone).
RowSumBound row_sum_bound(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                          const ContactState& contacts, int power_steps);
// The same into `out`, with `work` for the assembly: both keep their memory from one estimate to the next.
void row_sum_bound(const Scene& scene, const BondStiffness& k, const std::array<double, 3>& status_ratio,
                   const ContactState& contacts, int power_steps, AssembledStiffness& work, RowSumBound& out);

// Bond q's axial stiffness ratio changed by `change` since the bound was made: |K| grew by at most
// |change| k_n |b| |b|^T (b = (-n, 0, n, 0) over its ends). Raises the rows of its ends; returns the new step.
double raise_for_bond(RowSumBound& bound, const Scene& scene, const BondStiffness& k, std::size_t q, double change);

}  // namespace aerobpm
