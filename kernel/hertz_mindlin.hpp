#pragma once
// Visco-elastic Hertz-Mindlin contact (docs/model.md section 4): Hertz normal force with Tsuji-type damping
// c_n = eta sqrt(k_n m*) (k_n = 2 E* a, so the damping grows like overlap^(1/4) and the restitution does not
// depend on the impact speed), Mindlin tangential spring k_t = 8 G* a with the same damping ratio and a Coulomb
// cap mu_s F_n, and constant-torque rolling resistance mu_r F_n r opposing the relative rolling.
#include <array>
#include <cmath>

#include "kernel/params.hpp"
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

struct ContactPair {
  Vec3 normal;      // unit, from body i to body j
  double overlap;   // > 0
  double radius;    // equivalent Hertz radius R*
  double mass;      // reduced mass m*
  double e_star, g_star;
};

struct ContactResult {
  Vec3 force;        // on body j (body i receives -force)
  double normal;     // normal force magnitude F_n >= 0
  double stiffness;  // current normal stiffness k_n = 2 E* a (for the time step)
};

// Force on body j for relative contact-point velocity v_rel (j relative to i). `spring` is the tangential spring
// history of the pair; it is turned into the current tangent plane, advanced by v_t dt and capped at sliding.
[[gnu::always_inline]] inline ContactResult hertz_mindlin_force(const ContactLaw& law, const ContactPair& c, const Vec3& v_rel,
                                         Vec3& spring, double dt) {
  const Vec3& n = c.normal;
  const double a = std::sqrt(c.radius * c.overlap);
  const double kn = 2.0 * c.e_star * a;
  const double vn = v_rel.dot(n);
  double fn = (4.0 / 3.0) * c.e_star * a * c.overlap - law.damping * std::sqrt(kn * c.mass) * vn;
  if (fn < 0.0) fn = 0.0;  // no attraction at the end of a damped contact

  // Rigid rotation of the spring into the current tangent plane (keep its length).
  const double s2 = spring.squaredNorm();
  if (s2 > 0.0) {
    spring -= spring.dot(n) * n;
    const double p2 = spring.squaredNorm();
    if (p2 > 0.0) spring *= std::sqrt(s2 / p2);
  }
  const Vec3 vt = v_rel - vn * n;
  spring += vt * dt;
  const double kt = 8.0 * c.g_star * a;
  const double ct = law.damping * std::sqrt(kt * c.mass);
  Vec3 ft = -kt * spring - ct * vt;
  const double cap = law.sliding_friction * fn;
  const double ft2 = ft.squaredNorm();
  if (ft2 > cap * cap) {
    ft *= cap / std::sqrt(ft2);
    spring = -(ft + ct * vt) / kt;  // the spring sits at the sliding limit
  }
  return {fn * n + ft, fn, kn};
}

// Constant-torque rolling resistance on body i for relative rolling w_roll = (w_i - w_j) with the normal part
// removed. The magnitude is capped so that one step cannot reverse the relative rolling (avoids chatter).
inline Vec3 rolling_moment(double mu_r, double fn, double r_i, const Vec3& w_roll, double inertia_rel, double dt) {
  const double w = w_roll.norm();
  if (w == 0.0) return Vec3::Zero();
  const double m = std::min(mu_r * fn * r_i, inertia_rel * w / dt);
  return (-m / w) * w_roll;
}

}  // namespace aerobpm
