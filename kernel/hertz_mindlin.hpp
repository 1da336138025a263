#pragma once
// Visco-elastic Hertz-Mindlin contact (docs/model.md section 4): Hertz normal force with Tsuji-type damping
// c_n = eta sqrt(k_n m*) (k_n = 2 E* a, so the damping grows like overlap^(1/4) and the restitution does not
// depend on the impact speed), Mindlin tangential spring k_t = 8 G* a with the same damping ratio and a Coulomb
// cap mu_s F_n, and constant-torque rolling resistance mu_r F_n r opposing the relative rolling.
#include <array>
#include <cmath>

#include "kernel/params.hpp"
#include "kernel/simd.hpp"
#include "kernel/v3.hpp"
#include "kernel/vec3.hpp"

namespace aerobpm {

// The eta for which a Hertz contact with damping eta sqrt(k_n m*) restitutes e (found by integrating the
// dimensionless collision once; see docs/contacts.md). The common 2 sqrt(5/6) zeta formula holds only without
// the clipping of the normal force at zero, which makes the spheres leave faster.
double hertz_damping_for_restitution(double e);
// The restitution a given eta produces (the forward map, used to invert and to test).
double hertz_restitution_for_damping(double eta);

struct ContactLaw {
  double sliding_friction = 0.1;
  double rolling_friction = 0.05;
  double restitution = 0.5;
  // eta, derived from the restitution (not a key): set it again after changing the restitution.
  double damping = hertz_damping_for_restitution(restitution);
  static constexpr std::array<Field<ContactLaw>, 3> fields{{
      {{"sliding_friction", 1.0, 0.0, 10.0, "Coulomb friction coefficient mu_s (paper, Table 1: 0.1)"},
       &ContactLaw::sliding_friction},
      {{"rolling_friction", 1.0, 0.0, 10.0, "rolling resistance coefficient mu_r (paper: 0.05)"},
       &ContactLaw::rolling_friction},
      {{"restitution", 1.0, 0.01, 1.0, "normal coefficient of restitution e (not given by the paper)"},
       &ContactLaw::restitution},
  }};
};

// E* = [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]^-1 and G* = [(2 - nu1)/G1 + (2 - nu2)/G2]^-1.
inline double effective_youngs(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}
inline double effective_shear(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) / e1 + 2.0 * (2.0 - nu2) * (1.0 + nu2) / e2);
}
// k_t / k_n of a contact: Mindlin's 8 G* a over Hertz's 2 E* a (for the time-step bounds).
inline double tangential_stiffness_ratio(double e1, double nu1, double e2, double nu2) {
  return 4.0 * effective_shear(e1, nu1, e2, nu2) / effective_youngs(e1, nu1, e2, nu2);
}

// One contact, or one per lane (T = double or simd::Pack; the law is written once for both, bit for bit).
template <class T>
struct ContactPair {
  detail::V3<T> normal;  // unit, from body i to body j
  T overlap;             // > 0
  T radius;              // equivalent Hertz radius R*
  T mass;                // reduced mass m*
  T e_star, g_star;
};

template <class T>
struct ContactResult {
  detail::V3<T> force;  // on body j (body i receives -force)
  T normal;             // normal force magnitude F_n >= 0
  T stiffness;          // current normal stiffness k_n = 2 E* a (for the time step)
};

// Force on body j for relative contact-point velocity v_rel (j relative to i). `spring` is the tangential spring
// history of the pair; it is turned into the current tangent plane, advanced by v_t dt and capped at sliding.
// The branches are selections, so that a pack computes every lane as the scalar code does.
template <class T>
[[gnu::always_inline]] inline ContactResult<T> hertz_mindlin_force(const ContactLaw& law, const ContactPair<T>& c,
                                                                   const detail::V3<T>& v_rel, detail::V3<T>& spring,
                                                                   double dt) {
  using detail::V3, simd::select, simd::sqrt;
  const T zero{};
  const V3<T>& n = c.normal;
  const T a = sqrt(c.radius * c.overlap);
  const T kn = 2.0 * c.e_star * a;
  const T vn = dot(v_rel, n);
  T fn = (4.0 / 3.0) * c.e_star * a * c.overlap - law.damping * sqrt(kn * c.mass) * vn;
  fn = select(fn < 0.0, zero, fn);  // no attraction at the end of a damped contact

  // Rigid rotation of the spring into the current tangent plane (keep its length).
  const T s2 = dot(spring, spring);
  const V3<T> in_plane = spring - dot(spring, n) * n;
  const T p2 = dot(in_plane, in_plane);
  spring = select(s2 > 0.0, select(p2 > 0.0, sqrt(s2 / p2) * in_plane, in_plane), spring);
  const V3<T> vt = v_rel - vn * n;
  spring = spring + dt * vt;
  const T kt = 8.0 * c.g_star * a;
  const T ct = law.damping * sqrt(kt * c.mass);
  V3<T> ft = (-kt) * spring - ct * vt;
  const T cap = law.sliding_friction * fn;
  const T ft2 = dot(ft, ft);
  const auto sliding = ft2 > cap * cap;
  ft = select(sliding, (cap / sqrt(ft2)) * ft, ft);
  spring = select(sliding, -(ft + ct * vt) / kt, spring);  // the spring sits at the sliding limit
  return {fn * n + ft, fn, kn};
}

// Constant-torque rolling resistance on body i for relative rolling w_roll = (w_i - w_j) with the normal part
// removed. The magnitude is capped so that one step cannot reverse the relative rolling (avoids chatter).
template <class T>
[[gnu::always_inline]] inline detail::V3<T> rolling_moment(double mu_r, const T& fn, const T& r_i,
                                                           const detail::V3<T>& w_roll, const T& inertia_rel,
                                                           double dt) {
  using simd::select;
  const T zero{};
  const T w = simd::sqrt(dot(w_roll, w_roll));
  const T torque = mu_r * fn * r_i, stop = inertia_rel * w / dt;
  const T m = select(stop < torque, stop, torque);  // std::min(torque, stop)
  return select(w == 0.0, detail::V3<T>{zero, zero, zero}, (-m / w) * w_roll);
}

}  // namespace aerobpm
