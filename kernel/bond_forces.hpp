#pragma once
// Phase 1 for bonds: every bond computes its force and moments into its own slot (no atomics). The normal force
// follows the bond law `Law`; tangential force, bending and torsion are the incremental elastic beam of
// docs/model.md section 3, their stored vectors turned with the bond axis every step.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kernel/bond_law.hpp"
#include "kernel/bonds.hpp"
#include "kernel/parallel.hpp"
#include "kernel/particles.hpp"
#include "kernel/simd.hpp"
#include "kernel/v3.hpp"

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
// The smallest rotation taking unit a onto unit b, applied to vectors perpendicular to a. Both stored beam
// vectors of a bond turn with the same axis, so k = a x b, c = a . b and 1/(1+c) are computed once per bond.
// For the nearly parallel axes of consecutive steps 1/(1+c) is a series in (1-c) ~ angle^2/2 (exact to ~1e-18
// for the angles of one step; the division is kept for large turns).
template <class T>
struct AxisTurn {
  V3<T> k;
  T c, inv;
  [[gnu::always_inline]] AxisTurn(const V3<T>& a, const V3<T>& b) : k(cross(a, b)), c(dot(a, b)) {
    const T e = 1.0 - c;
    inv = simd::select(e < 1e-4, 0.5 * (1.0 + 0.5 * e * (1.0 + 0.5 * e)), 1.0 / (1.0 + c));
  }
  [[gnu::always_inline]] V3<T> apply(const V3<T>& v) const { return c * v + cross(k, v) + (dot(k, v) * inv) * k; }
};
// The rotation by rotation vector psi (Rodrigues), with sin(t)/t and (1 - cos t)/t^2 as series: exact to
// ~t^8 for the small rotations of one step, and no trigonometric calls in the inner loop. The coefficients
// are reciprocals folded at compile time: dividing by 6, 20, ... would cost six divisions per bond.
template <class T>
struct SmallRotation {
  V3<T> psi;
  T a, b;
  [[gnu::always_inline]] explicit SmallRotation(const V3<T>& p) : psi(p) {
    const T t2 = dot(p, p);
    a = 1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * (1.0 / 20.0) * (1.0 - t2 * (1.0 / 42.0)));
    b = 0.5 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 30.0) * (1.0 - t2 * (1.0 / 56.0)));
  }
  [[gnu::always_inline]] V3<T> minus_identity(const V3<T>& v) const {  // (R - I) v
    const V3<T> c = cross(psi, v);
    return a * c + b * cross(psi, c);
  }
  [[gnu::always_inline]] V3<T> apply(const V3<T>& v) const { return v + minus_identity(v); }
};

// What one step of the ends does to a bond before its law is evaluated. Inputs: the bond vector d = x_j - x_i,
// the displacement difference dd = dt (v_j - v_i), the end spins, the stored beam vectors and L0.
template <class T>
struct BondMotion {
  V3<T> d, n, du, w_rel;
  V3<T> ft, mb;  // stored tangential force and bending moment, turned with the bond
  T len, c;      // length and compressive strain c = -eps

  [[gnu::always_inline]] BondMotion(const V3<T>& d_, const V3<T>& dd, const V3<T>& wi, const V3<T>& wj,
                                    const V3<T>& ft0, const V3<T>& mb0, const T& l0, double dt)
      : d(d_), w_rel(wj - wi) {
    // The length: this sum order is the one of Eigen's norm(), which the tests use to check the law state.
    len = simd::sqrt(dot(d, d));
    n = (1.0 / len) * d;
    // The bond vector changed by dd; a rigid motion with the mean rotation psi of the two ends would have
    // changed it by (R - I) d_old. What is left, du, deforms the bond at its centre. The stored beam vectors
    // follow the mean rotation and then the rest of the turn of the axis. Both are exact for a rigid rotation
    // of the pair about any axis, so such a rotation produces no spurious load.
    const SmallRotation<T> rot((0.5 * dt) * (wi + wj));
    du = dd - rot.minus_identity(d - dd);
    const V3<T> d_rigid = d - du;  // = R d_old
    const V3<T> n_rigid = (1.0 / simd::sqrt(dot(d_rigid, d_rigid))) * d_rigid;
    const AxisTurn<T> turn(n_rigid, n);
    ft = turn.apply(rot.apply(ft0));
    mb = turn.apply(rot.apply(mb0));
    ft = ft - dot(ft, n) * n;  // remove round-off drift out of the plane
    mb = mb - dot(mb, n) * n;
    // (L0 - L) is exact (Sterbenz), so c has full relative precision even near zero strain.
    c = (l0 - len) / l0;
  }
};

// The elastic beam after the law gave the normal stress sigma: shear from the tangential part of du, bending
// and torsion from the relative rotation of the ends; the force on `second` and the moments on both ends.
template <class T>
struct BeamUpdate {
  V3<T> ft, mb;  // new stored state
  T mt;
  V3<T> force, moment_first, moment_second;

  [[gnu::always_inline]] BeamUpdate(const BondMotion<T>& m, const T& sigma, const T& area, const T& k_shear,
                                    const T& k_bending, const T& k_torsion, const T& mt0, double dt) {
    ft = m.ft - k_shear * (m.du - dot(m.du, m.n) * m.n);
    const T w_n = dot(m.w_rel, m.n);
    mb = m.mb - (k_bending * dt) * (m.w_rel - w_n * m.n);
    mt = mt0 - k_torsion * dt * w_n;
    const V3<T> lever = cross(-0.5 * m.d, ft);  // moment of the shear force about either centre
    const V3<T> m_pair = mb + mt * m.n;
    force = (sigma * area) * m.n + ft;
    moment_second = m_pair + lever;
    moment_first = lever - m_pair;
  }
};


// The law step of one bond, shared by both loops: updates status and c_max, counts a change of state and the
// stiffest axial eigenvalue it brings (for the time step). Returns the normal stress; false in `live` when the
// bond is (or just got) broken.
template <class Law, bool Breakage>
[[gnu::always_inline]] inline double law_step(const Law& law, double c, double e,
                                              double break_strain, double k_normal, const double* axial_weight,
                                              std::size_t b, BondStatus& status, double& c_max,
                                              std::uint32_t& changes, double& max_eig) {
  const BondStatus before = status;
  const double sigma = Law::stress(law, c, e, status, c_max);
  if constexpr (Breakage) {
    if (-c > break_strain) status = BondStatus::broken;
  }
  if (status != before) {
    ++changes;
    if (axial_weight) max_eig = std::max(max_eig, Law::stiffness_ratio(law, status) * k_normal * axial_weight[b]);
  }
  return sigma;
}

inline void clear_slot(BondSlots& out, std::size_t b) {
  out.force[b].setZero(), out.moment_first[b].setZero(), out.moment_second[b].setZero();
}
inline void break_bond(Bonds& bonds, BondSlots& out, std::size_t b) {
  bonds.status[b] = BondStatus::broken;
  bonds.tangential_force[b].setZero(), bonds.bending_moment[b].setZero(), bonds.torsion_moment[b] = 0.0;
  clear_slot(out, b);
}
}  // namespace detail

// `velocity` and `angular_velocity` are the half-step values, so velocity * dt is the displacement of this step
// (dt = 0 evaluates the current state without increments). axial_weight[b] = deg_i/m_i + deg_j/m_j (time step).
//
// The bonds are processed simd::kLanes at a time: the geometry and the beam run on packs (one bond per lane),
// the branchy law runs lane by lane in between. Blocks start at multiples of kLanes whatever the thread count,
// and lanes past the last bond repeat it without storing anything, so the result does not depend on threads.
// Bitwise equal to compute_bond_forces_one_by_one (tests/kernel/reference_forces.hpp).
template <class Law, bool Breakage>
BondPassResult compute_bond_forces(const Law& law, Bonds& bonds, const BondStiffness& k,
                                   const Particles& p, double dt, double break_strain,
                                   const double* axial_weight, BondSlots& out) {
  using detail::V3, simd::Pack, simd::kLanes, simd::gather;
  const std::size_t nb = bonds.size();
  if (nb == 0) return {};
  const std::size_t blocks = (nb + kLanes - 1) / kLanes;
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  const std::uint32_t* first = bonds.first.data();
  const std::uint32_t* second = bonds.second.data();
  std::uint32_t changes = 0;
  double max_eig = 0.0;
#pragma omp parallel for schedule(static) if (nb > kParallelThreshold) reduction(+ : changes) reduction(max : max_eig)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t b0 = blk * kLanes;
    const std::size_t lanes = std::min<std::size_t>(kLanes, nb - b0);
    // Full blocks load their bonds' own data with wide loads and their ends' with hardware gathers; the last,
    // partly filled block assembles packs from scalars (same values, lanes past the end repeat its last bond).
    const bool full = lanes == kLanes;
    auto bond = [&](std::size_t l) AEROBPM_INLINE { return b0 + std::min(l, lanes - 1); };
    auto own1 = [&](const std::vector<double>& a) AEROBPM_INLINE {
      return full ? simd::load(a.data() + b0) : gather([&](std::size_t l) { return a[bond(l)]; });
    };
    auto own3 = [&](const std::vector<Vec3>& a) AEROBPM_INLINE {
      if (full) {
        const simd::Packs3 r = simd::load3(a[b0].data());
        return V3<Pack>{r.x, r.y, r.z};
      }
      auto c = [&](int k) AEROBPM_INLINE { return gather([&](std::size_t l) { return a[bond(l)][k]; }); };
      return V3<Pack>{c(0), c(1), c(2)};
    };
    auto ends3 = [&](const Vec3* a, const std::uint32_t* end) AEROBPM_INLINE {
      if (full) {
        const double* base = a->data();
        return V3<Pack>{simd::gather3(base, end + b0, 0), simd::gather3(base, end + b0, 1),
                        simd::gather3(base, end + b0, 2)};
      }
      auto c = [&](int k) AEROBPM_INLINE { return gather([&](std::size_t l) { return a[end[bond(l)]][k]; }); };
      return V3<Pack>{c(0), c(1), c(2)};
    };

    if (const std::uint32_t* ahead = simd::block_ahead(second, b0, nb))
      simd::prefetch3(x->data(), ahead), simd::prefetch3(v->data(), ahead), simd::prefetch3(w->data(), ahead);
    const V3<Pack> d = ends3(x, second) - ends3(x, first);
    const V3<Pack> dd = dt * (ends3(v, second) - ends3(v, first));
    const detail::BondMotion<Pack> m(d, dd, ends3(w, first), ends3(w, second), own3(bonds.tangential_force),
                                     own3(bonds.bending_moment), own1(bonds.length0), dt);

    double sigma[kLanes];
    bool live[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t b = bond(l);
      BondStatus status = bonds.status[b];
      live[l] = status != BondStatus::broken;
      sigma[l] = 0.0;
      if (l >= lanes) continue;  // a padding lane: its bond belongs to another lane
      if (!live[l]) {
        detail::clear_slot(out, b);
        continue;
      }
      double c_max = bonds.max_compression[b];
      sigma[l] = detail::law_step<Law, Breakage>(law, m.c[l], bonds.youngs_modulus[b], break_strain, k.normal[b],
                                                 axial_weight, b, status, c_max, changes, max_eig);
      if (status == BondStatus::broken) {
        live[l] = false;
        detail::break_bond(bonds, out, b);
        continue;
      }
      bonds.status[b] = status;
      bonds.max_compression[b] = c_max;
    }

    const detail::BeamUpdate<Pack> u(m, simd::load(sigma), own1(k.area), own1(k.shear), own1(k.bending),
                                     own1(k.torsion), own1(bonds.torsion_moment), dt);
    bool all_live = full;
    for (std::size_t l = 0; l < kLanes; ++l) all_live = all_live && live[l];
    if (all_live) {
      auto put3 = [](const V3<Pack>& a, std::vector<Vec3>& to, std::size_t at) AEROBPM_INLINE {
        simd::store3(a.x, a.y, a.z, to[at].data());
      };
      put3(u.ft, bonds.tangential_force, b0);
      put3(u.mb, bonds.bending_moment, b0);
      simd::store(u.mt, bonds.torsion_moment.data() + b0);
      put3(u.force, out.force, b0);
      put3(u.moment_first, out.moment_first, b0);
      put3(u.moment_second, out.moment_second, b0);
      continue;
    }
    for (std::size_t l = 0; l < lanes; ++l) {
      const std::size_t b = b0 + l;
      if (!live[l]) continue;
      auto put = [l](const V3<Pack>& a, Vec3& to) AEROBPM_INLINE { to = Vec3(a.x[l], a.y[l], a.z[l]); };
      put(u.ft, bonds.tangential_force[b]);
      put(u.mb, bonds.bending_moment[b]);
      bonds.torsion_moment[b] = u.mt[l];
      put(u.force, out.force[b]);
      put(u.moment_first, out.moment_first[b]);
      put(u.moment_second, out.moment_second[b]);
    }
  }
  return {changes, max_eig};
}

}  // namespace aerobpm
