#pragma once
// Phase 1 for contacts: every candidate pair of the Verlet list and every particle-wall candidate computes its
// Hertz-Mindlin force into its own slot. Candidates that do not touch write zeros and forget their history.
// Particle pairs run on packs of simd::kLanes pairs, as the bonds do; wall contacts (a few per cent of them) one
// at a time.
#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "kernel/hertz_mindlin.hpp"
#include "kernel/neighbor_list.hpp"
#include "kernel/parallel.hpp"
#include "kernel/particles.hpp"
#include "kernel/walls.hpp"

namespace aerobpm {

struct ContactSlots {
  std::vector<Vec3> force;          // on `second` (pairs) or on the particle (walls)
  std::vector<Vec3> moment_first;   // pairs only
  std::vector<Vec3> moment_second;  // on `second` (pairs) or on the particle (walls)
  std::vector<double> stiffness;    // current normal stiffness, 0 when not touching
  void resize(std::size_t n, bool pairs) {
    force.assign(n, Vec3::Zero());
    moment_first.assign(pairs ? n : 0, Vec3::Zero());
    moment_second.assign(n, Vec3::Zero());
    stiffness.assign(n, 0.0);
  }
};

// The contacts a time-step bound looks at: the lists and their slots (null when the effect is off).
struct ContactState {
  const PairList* pairs = nullptr;
  const ContactSlots* pair_slots = nullptr;
  const WallPairList* wall_pairs = nullptr;
  const ContactSlots* wall_slots = nullptr;
};

// Per pair constants of the contact law, computed when the Verlet list is built (not every step).
struct PairConstants {
  std::vector<double> radius, mass, e_star, g_star, inertia;  // R*, m*, E*, G*, I_i I_j / (I_i + I_j)
  void compute(const PairList& pairs, const Particles& p) {
    const std::size_t n = pairs.size();
    radius.resize(n), mass.resize(n), e_star.resize(n), g_star.resize(n), inertia.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = pairs.first[k], j = pairs.second[k];
      radius[k] = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      mass[k] = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      e_star[k] = effective_youngs(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
      g_star[k] = effective_shear(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
      inertia[k] = p.inertia[i] * p.inertia[j] / (p.inertia[i] + p.inertia[j]);
    }
  }
  // The constants of the pairs `from` picks out of the list `all` was computed for.
  void select(const PairConstants& all, const std::vector<std::uint32_t>& from) {
    auto pick = [&](std::vector<double>& to, const std::vector<double>& of) {
      to.resize(from.size());
      for (std::size_t k = 0; k < from.size(); ++k) to[k] = of[from[k]];
    };
    pick(radius, all.radius), pick(mass, all.mass), pick(e_star, all.e_star), pick(g_star, all.g_star);
    pick(inertia, all.inertia);
  }
};

namespace detail {
// One pack (or one pair, T = double) of candidate pairs: the geometry, the law, the moments. `touch` says which
// lanes touch; the others are computed too (on meaningless numbers) and replaced by zeros by the caller.
template <class T>
struct PairUpdate {
  V3<T> force, moment_first, moment_second, spring;
  T stiffness;
  decltype(T{} < T{}) touch;

  template <bool Rolling>
  [[gnu::always_inline]] PairUpdate(const ContactLaw& law, const V3<T>& xi, const V3<T>& xj, const T& ri,
                                    const T& rj, const V3<T>& vi, const V3<T>& vj, const V3<T>& wi, const V3<T>& wj,
                                    const ContactPair<T>& constants, const T& inertia, const V3<T>& spring0,
                                    double dt, std::bool_constant<Rolling>) {
    const V3<T> d = xj - xi;
    const T rsum = ri + rj;
    const T dist2 = dot(d, d);
    touch = dist2 < rsum * rsum;
    const T dist = simd::sqrt(dist2);
    ContactPair<T> c = constants;
    c.normal = d / dist;
    c.overlap = rsum - dist;
    const T li = ri - 0.5 * c.overlap, lj = rj - 0.5 * c.overlap;  // centre to contact point
    const V3<T> v_rel = vj - vi - cross(lj * wj + li * wi, c.normal);
    spring = spring0;
    const ContactResult<T> res = hertz_mindlin_force(law, c, v_rel, spring, dt);
    const V3<T> nxft = cross(c.normal, res.force);  // the normal part has no moment
    moment_first = (-li) * nxft, moment_second = (-lj) * nxft;
    if constexpr (Rolling) {
      V3<T> roll = wi - wj;
      roll = roll - dot(roll, c.normal) * c.normal;
      moment_first = moment_first + rolling_moment(law.rolling_friction, res.normal, ri, roll, inertia, dt);
      moment_second = moment_second + rolling_moment(law.rolling_friction, res.normal, rj, -roll, inertia, dt);
    }
    force = res.force;
    stiffness = res.stiffness;
  }
};

inline void clear_pair_slot(ContactSlots& out, std::vector<Vec3>& spring, std::size_t k) {
  spring[k].setZero(), out.force[k].setZero(), out.moment_first[k].setZero(), out.moment_second[k].setZero();
  out.stiffness[k] = 0.0;
}
}  // namespace detail

// The pairs are processed simd::kLanes at a time, as the bonds (bond_forces.hpp): blocks start at multiples of
// kLanes whatever the thread count, a block without a touching pair only clears its slots, and lanes past the
// last pair repeat it without storing anything. Bitwise equal to compute_pair_forces_one_by_one
// (tests/kernel/reference_forces.hpp).
template <bool Rolling>
void compute_pair_forces(const ContactLaw& law, const PairList& pairs, const PairConstants& pc, const Particles& p,
                         double dt, std::vector<Vec3>& spring, ContactSlots& out) {
  using detail::V3, simd::Pack, simd::kLanes;
  const std::size_t np = pairs.size();
  if (np == 0) return;
  const std::size_t blocks = (np + kLanes - 1) / kLanes;
  const double* x = p.position.data()->data();
  const double* v = p.velocity.data()->data();
  const double* w = p.angular_velocity.data()->data();
  const double* r = p.radius.data();
#pragma omp parallel for schedule(static) if (np > kParallelThreshold)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t k0 = blk * kLanes;
    const std::size_t lanes = std::min<std::size_t>(kLanes, np - k0);
    const bool full = lanes == kLanes;
    // The ends' indices; a partly filled block repeats its last pair in the lanes past the end.
    std::uint32_t fi[kLanes], si[kLanes];
    const std::uint32_t* first = pairs.first.data() + k0;
    const std::uint32_t* second = pairs.second.data() + k0;
    if (!full) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        const std::size_t last = std::min(l, lanes - 1);
        fi[l] = first[last], si[l] = second[last];
      }
      first = fi, second = si;
    }
    auto ends3 = [&](const double* a, const std::uint32_t* end) AEROBPM_INLINE {
      return V3<Pack>{simd::gather3(a, end, 0), simd::gather3(a, end, 1), simd::gather3(a, end, 2)};
    };
    auto own1 = [&](const std::vector<double>& a) AEROBPM_INLINE {
      return full ? simd::load(a.data() + k0)
                  : simd::gather([&](std::size_t l) { return a[k0 + std::min(l, lanes - 1)]; });
    };
    auto own3 = [&](const std::vector<Vec3>& a) AEROBPM_INLINE {
      if (full) {
        const simd::Packs3 q = simd::load3(a[k0].data());
        return V3<Pack>{q.x, q.y, q.z};
      }
      auto c = [&](int k) AEROBPM_INLINE {
        return simd::gather([&](std::size_t l) { return a[k0 + std::min(l, lanes - 1)][k]; });
      };
      return V3<Pack>{c(0), c(1), c(2)};
    };
    if (const std::uint32_t* ahead = simd::block_ahead(pairs.second.data(), k0, np))
      simd::prefetch3(x, ahead), simd::prefetch1(r, ahead);
    const V3<Pack> xi = ends3(x, first), xj = ends3(x, second);
    const Pack ri = simd::gather1(r, first), rj = simd::gather1(r, second);
    // Most candidates of a Verlet list do not touch: a block of them only clears its slots.
    const V3<Pack> d = xj - xi;
    const Pack rsum = ri + rj;
    if (!simd::any(dot(d, d) < rsum * rsum)) {
      for (std::size_t l = 0; l < lanes; ++l) detail::clear_pair_slot(out, spring, k0 + l);
      continue;
    }
    ContactPair<Pack> constants;
    constants.radius = own1(pc.radius), constants.mass = own1(pc.mass);
    constants.e_star = own1(pc.e_star), constants.g_star = own1(pc.g_star);
    const detail::PairUpdate<Pack> u(law, xi, xj, ri, rj, ends3(v, first), ends3(v, second), ends3(w, first),
                                     ends3(w, second), constants, own1(pc.inertia), own3(spring), dt,
                                     std::bool_constant<Rolling>{});
    const Pack zero{};
    const V3<Pack> none{zero, zero, zero};
    const V3<Pack> f = detail::select(u.touch, u.force, none), mi = detail::select(u.touch, u.moment_first, none),
                   mj = detail::select(u.touch, u.moment_second, none), sp = detail::select(u.touch, u.spring, none);
    const Pack kn = simd::select(u.touch, u.stiffness, zero);
    if (full) {
      auto put3 = [&](const V3<Pack>& a, std::vector<Vec3>& to) AEROBPM_INLINE {
        simd::store3(a.x, a.y, a.z, to[k0].data());
      };
      put3(f, out.force), put3(mi, out.moment_first), put3(mj, out.moment_second), put3(sp, spring);
      simd::store(kn, out.stiffness.data() + k0);
      continue;
    }
    for (std::size_t l = 0; l < lanes; ++l) {
      auto put = [l](const V3<Pack>& a, Vec3& to) AEROBPM_INLINE { to = Vec3(a.x[l], a.y[l], a.z[l]); };
      put(f, out.force[k0 + l]), put(mi, out.moment_first[k0 + l]), put(mj, out.moment_second[k0 + l]);
      put(sp, spring[k0 + l]);
      out.stiffness[k0 + l] = kn[l];
    }
  }
}

template <bool Rolling>
void compute_wall_forces(const ContactLaw& law, const WallPairList& pairs, const std::vector<Wall>& walls,
                         const Particles& p, double dt, std::vector<Vec3>& spring, ContactSlots& out) {
  using detail::V3, detail::load, detail::store;
  const std::size_t np = pairs.size();
#pragma omp parallel for schedule(static) if (np > kParallelThreshold)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pairs.particle[k];
    const Wall& wall = walls[pairs.wall[k]];
    const double ri = p.radius[i];
    const WallGeometry g = wall_geometry(wall, p.position[i]);
    if (g.distance >= ri) {
      spring[k].setZero(), out.force[k].setZero(), out.moment_second[k].setZero();
      out.stiffness[k] = 0.0;
      continue;
    }
    // Body i of the contact is the wall, body j the particle; the normal points from the wall to the particle.
    ContactPair<double> c;
    c.normal = load(g.normal);
    c.overlap = ri - g.distance;
    c.radius = wall_contact_radius(g, ri);
    c.mass = p.mass[i];
    c.e_star = effective_youngs(p.youngs_modulus[i], p.poisson[i], wall.youngs_modulus, wall.poisson);
    c.g_star = effective_shear(p.youngs_modulus[i], p.poisson[i], wall.youngs_modulus, wall.poisson);
    const double li = ri - 0.5 * c.overlap;
    const V3<double> wi = load(p.angular_velocity[i]);
    const V3<double> v_rel = load(p.velocity[i]) - li * cross(wi, c.normal) - load(wall.velocity);
    V3<double> s = load(spring[k]);
    const ContactResult<double> res = hertz_mindlin_force(law, c, v_rel, s, dt);
    V3<double> m = (-li) * cross(c.normal, res.force);
    if constexpr (Rolling) {
      const V3<double> roll = wi - dot(wi, c.normal) * c.normal;
      m = m + rolling_moment(law.rolling_friction, res.normal, ri, roll, p.inertia[i], dt);
    }
    store(s, spring[k]);
    store(res.force, out.force[k]);
    store(m, out.moment_second[k]);
    out.stiffness[k] = res.stiffness;
  }
}

}  // namespace aerobpm
