#pragma once
// Phase 1 for contacts: every candidate pair of the Verlet list and every particle-wall candidate computes its
// Hertz-Mindlin force into its own slot. Candidates that do not touch write zeros and forget their history.
#include <cstdint>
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
};

template <bool Rolling>
void compute_pair_forces(const ContactLaw& law, const PairList& pairs, const PairConstants& pc, const Particles& p,
                         double dt, std::vector<Vec3>& spring, ContactSlots& out) {
  const std::size_t np = pairs.size();
  const Vec3* x = p.position.data();
  const Vec3* v = p.velocity.data();
  const Vec3* w = p.angular_velocity.data();
  const double* r = p.radius.data();
#pragma omp parallel for schedule(static) if (np > kParallelThreshold)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pairs.first[k], j = pairs.second[k];
    const Vec3 d = x[j] - x[i];
    const double rsum = r[i] + r[j];
    const double dist2 = d.squaredNorm();
    if (dist2 >= rsum * rsum) {
      spring[k].setZero(), out.force[k].setZero(), out.moment_first[k].setZero(), out.moment_second[k].setZero();
      out.stiffness[k] = 0.0;
      continue;
    }
    const double dist = std::sqrt(dist2);
    ContactPair c;
    c.normal = d / dist;
    c.overlap = rsum - dist;
    c.radius = pc.radius[k];
    c.mass = pc.mass[k];
    c.e_star = pc.e_star[k];
    c.g_star = pc.g_star[k];
    const double li = r[i] - 0.5 * c.overlap, lj = r[j] - 0.5 * c.overlap;  // centre to contact point
    const Vec3 v_rel = v[j] - v[i] - (lj * w[j] + li * w[i]).cross(c.normal);
    const ContactResult res = hertz_mindlin_force(law, c, v_rel, spring[k], dt);
    const Vec3 nxft = c.normal.cross(res.force);  // the normal part has no moment
    Vec3 mi = -li * nxft, mj = -lj * nxft;
    if constexpr (Rolling) {
      Vec3 roll = w[i] - w[j];
      roll -= roll.dot(c.normal) * c.normal;
      const double i_rel = pc.inertia[k];
      mi += rolling_moment(law.rolling_friction, res.normal, r[i], roll, i_rel, dt);
      mj += rolling_moment(law.rolling_friction, res.normal, r[j], -roll, i_rel, dt);
    }
    out.force[k] = res.force;
    out.moment_first[k] = mi;
    out.moment_second[k] = mj;
    out.stiffness[k] = res.stiffness;
  }
}

template <bool Rolling>
void compute_wall_forces(const ContactLaw& law, const WallPairList& pairs, const std::vector<Wall>& walls,
                         const Particles& p, double dt, std::vector<Vec3>& spring, ContactSlots& out) {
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
    ContactPair c;
    c.normal = g.normal;
    c.overlap = ri - g.distance;
    c.radius = wall_contact_radius(g, ri);
    c.mass = p.mass[i];
    c.e_star = effective_youngs(p.youngs_modulus[i], p.poisson[i], wall.youngs_modulus, wall.poisson);
    c.g_star = effective_shear(p.youngs_modulus[i], p.poisson[i], wall.youngs_modulus, wall.poisson);
    const double li = ri - 0.5 * c.overlap;
    const Vec3& wi = p.angular_velocity[i];
    const Vec3 v_rel = p.velocity[i] - li * wi.cross(c.normal) - wall.velocity;
    const ContactResult res = hertz_mindlin_force(law, c, v_rel, spring[k], dt);
    Vec3 m = -li * c.normal.cross(res.force);
    if constexpr (Rolling) {
      const Vec3 roll = wi - wi.dot(c.normal) * c.normal;
      m += rolling_moment(law.rolling_friction, res.normal, ri, roll, p.inertia[i], dt);
    }
    out.force[k] = res.force;
    out.moment_second[k] = m;
    out.stiffness[k] = res.stiffness;
  }
}

}  // namespace aerobpm
