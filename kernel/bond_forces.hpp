#pragma once
// Phase 1 for bonds: every bond computes its force and moments into its own slot (no atomics). The normal force
// follows the bond law `Law`; tangential force, bending and torsion are the incremental elastic beam of
// MODEL.md section 3, their stored vectors turned with the bond axis every step.
#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/bond_law.hpp"
#include "kernel/bonds.hpp"
#include "kernel/parallel.hpp"
#include "kernel/particles.hpp"

namespace aerobpm {

// Stiffnesses derived from E, nu, r_b, L0: k_n = E A / L0, k_t = G A / L0, k_b = E I / L0, k_tw = G J / L0.
struct BondStiffness {
  std::vector<double> area, normal, shear, bending, torsion;
  void compute(const Bonds& bonds);
};

// Per-bond results: force on `second` (`first` gets -force) and the moment on each end.
struct BondSlots {
  std::vector<Vec3> force, moment_first, moment_second;
  void resize(std::size_t n) {
    force.assign(n, Vec3::Zero());
    moment_first.assign(n, Vec3::Zero());
    moment_second.assign(n, Vec3::Zero());
  }
};

struct BondPassResult {
  std::uint32_t status_changes = 0;
  double max_axial_eigenvalue = 0.0;  // largest axial element eigenvalue among bonds that changed state
};

namespace detail {
// Plain 3-vectors for the bond loop. Eigen's cross() returns an evaluated Vector3d; GCC keeps such
// temporaries in stack memory, stores their lanes one by one and reads two back with one 16-byte load, which
// cannot be forwarded from the two stores (a stall of ~20 cycles, several per bond). The members of this
// struct are scalarised and stay in registers.
struct D3 {
  double x, y, z;
};
[[gnu::always_inline]] inline D3 load(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
[[gnu::always_inline]] inline void store(const D3& a, Vec3& v) { v.x() = a.x, v.y() = a.y, v.z() = a.z; }
[[gnu::always_inline]] inline D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[gnu::always_inline]] inline D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[gnu::always_inline]] inline D3 operator*(double s, const D3& a) { return {s * a.x, s * a.y, s * a.z}; }
[[gnu::always_inline]] inline double dot(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
[[gnu::always_inline]] inline D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The smallest rotation taking unit a onto unit b, applied to vectors perpendicular to a. Both stored beam
// vectors of a bond turn with the same axis, so k = a x b, c = a . b and 1/(1+c) are computed once per bond.
// For the nearly parallel axes of consecutive steps 1/(1+c) is a series in (1-c) ~ angle^2/2 (exact to ~1e-18
// for the angles of one step; the division is kept for large turns).
struct AxisTurn {
  D3 k;
  double c, inv;
  [[gnu::always_inline]] AxisTurn(const D3& a, const D3& b) : k(cross(a, b)), c(dot(a, b)) {
    const double e = 1.0 - c;
    inv = e < 1e-4 ? 0.5 * (1.0 + 0.5 * e * (1.0 + 0.5 * e)) : 1.0 / (1.0 + c);
  }
  [[gnu::always_inline]] D3 apply(const D3& v) const { return c * v + cross(k, v) + (dot(k, v) * inv) * k; }
};
// The rotation by rotation vector psi (Rodrigues), with sin(t)/t and (1 - cos t)/t^2 as series: exact to
// ~t^8 for the small rotations of one step, and no trigonometric calls in the inner loop. The coefficients
// are reciprocals folded at compile time: dividing by 6, 20, ... would cost six divisions per bond.
struct SmallRotation {
  D3 psi;
  double a, b;
  [[gnu::always_inline]] explicit SmallRotation(const D3& p) : psi(p) {
    const double t2 = dot(p, p);
    a = 1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * (1.0 / 20.0) * (1.0 - t2 * (1.0 / 42.0)));
    b = 0.5 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 30.0) * (1.0 - t2 * (1.0 / 56.0)));
  }
  [[gnu::always_inline]] D3 minus_identity(const D3& v) const {  // (R - I) v
    const D3 c = cross(psi, v);
    return a * c + b * cross(psi, c);
  }
  [[gnu::always_inline]] D3 apply(const D3& v) const { return v + minus_identity(v); }
};
}  // namespace detail

// `velocity` and `angular_velocity` are the half-step values, so velocity * dt is the displacement of this step
// (dt = 0 evaluates the current state without increments). axial_weight[b] = deg_i/m_i + deg_j/m_j (time step).
template <class Law, bool Breakage>
BondPassResult compute_bond_forces(const typename Law::Coeffs& law, Bonds& bonds, const BondStiffness& k,
                                   const Particles& p, double dt, double break_strain,
                                   const double* axial_weight, BondSlots& out) {
  using detail::D3, detail::load, detail::store, detail::dot, detail::cross;
  const std::size_t nb = bonds.size();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  std::uint32_t changes = 0;
  double max_eig = 0.0;
#pragma omp parallel for schedule(static) if (nb > kParallelThreshold) reduction(+ : changes) reduction(max : max_eig)
  for (std::size_t b = 0; b < nb; ++b) {
    BondStatus status = bonds.status[b];
    if (status == BondStatus::broken) {
      out.force[b].setZero(), out.moment_first[b].setZero(), out.moment_second[b].setZero();
      continue;
    }
    const std::uint32_t i = bonds.first[b], j = bonds.second[b];
    // The length as Eigen computes it: callers that check the law state recompute it with norm().
    const Vec3 d_vec = x[j] - x[i];
    const double len = d_vec.norm();
    const D3 d = load(d_vec);
    const D3 n = (1.0 / len) * d;
    const D3 wi = load(w[i]), wj = load(w[j]);

    // Kinematics of the step. The bond vector changed by dd; a rigid motion with the mean rotation psi of the
    // two ends would have changed it by (R - I) d_old. What is left, du, deforms the bond at its centre. The
    // stored beam vectors follow the mean rotation and then the rest of the turn of the axis. Both are exact
    // for a rigid rotation of the pair about any axis, so such a rotation produces no spurious load.
    const D3 dd = dt * (load(v[j]) - load(v[i]));
    const detail::SmallRotation rot((0.5 * dt) * (wi + wj));
    const D3 du = dd - rot.minus_identity(d - dd);
    const D3 d_rigid = d - du;  // = R d_old
    const D3 n_rigid = (1.0 / std::sqrt(dot(d_rigid, d_rigid))) * d_rigid;
    const detail::AxisTurn turn(n_rigid, n);
    D3 ft = turn.apply(rot.apply(load(bonds.tangential_force[b])));
    D3 mb = turn.apply(rot.apply(load(bonds.bending_moment[b])));
    ft = ft - dot(ft, n) * n;  // remove round-off drift out of the plane
    mb = mb - dot(mb, n) * n;

    // Normal force from the law; compressive strain c = -eps.
    // (L0 - L) is exact (Sterbenz), so c has full relative precision even near zero strain.
    const double l0 = bonds.length0[b];
    const double c = (l0 - len) / l0;
    const BondStatus before = status;
    double c_max = bonds.max_compression[b];
    const double sigma = Law::stress(law, c, bonds.youngs_modulus[b], status, c_max);
    if constexpr (Breakage) {
      if (-c > break_strain) status = BondStatus::broken;
    }
    if (status != before) {
      ++changes;
      if (axial_weight)
        max_eig = std::max(max_eig, Law::stiffness_ratio(law, status) * k.normal[b] * axial_weight[b]);
      if (status == BondStatus::broken) {
        bonds.status[b] = status;
        bonds.tangential_force[b].setZero(), bonds.bending_moment[b].setZero(), bonds.torsion_moment[b] = 0.0;
        out.force[b].setZero(), out.moment_first[b].setZero(), out.moment_second[b].setZero();
        continue;
      }
    }

    // Elastic beam increments: shear from the tangential part of du, bending and torsion from the relative
    // rotation of the ends.
    ft = ft - k.shear[b] * (du - dot(du, n) * n);
    const D3 w_rel = wj - wi;
    const double w_n = dot(w_rel, n);
    mb = mb - (k.bending[b] * dt) * (w_rel - w_n * n);
    const double mt = bonds.torsion_moment[b] - k.torsion[b] * dt * w_n;

    bonds.status[b] = status;
    bonds.max_compression[b] = c_max;
    store(ft, bonds.tangential_force[b]);
    store(mb, bonds.bending_moment[b]);
    bonds.torsion_moment[b] = mt;

    const D3 lever = cross(-0.5 * d, ft);  // moment of the shear force about either centre
    const D3 m_pair = mb + mt * n;
    store((sigma * k.area[b]) * n + ft, out.force[b]);
    store(m_pair + lever, out.moment_second[b]);
    store(lever - m_pair, out.moment_first[b]);
  }
  return {changes, max_eig};
}

}  // namespace aerobpm
