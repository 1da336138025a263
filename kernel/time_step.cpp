#include "kernel/time_step.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace aerobpm {

double rayleigh_time(double r, double m, double e, double nu) {
  const double rho = m / (4.0 / 3.0 * std::numbers::pi * r * r * r);
  const double g = e / (2.0 * (1.0 + nu));
  return std::numbers::pi * r * std::sqrt(rho / g) / (0.1631 * nu + 0.8766);
}

namespace {
// Number of active interactions per particle (at least 1), the divisor of its mass in the element bound.
std::vector<double> interaction_counts(const Scene& s, const ContactState& c) {
  std::vector<double> deg(s.particles.size(), 0.0);
  const Bonds& b = s.bonds;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.status[k] != BondStatus::broken) deg[b.first[k]] += 1.0, deg[b.second[k]] += 1.0;
  if (c.pairs)
    for (std::size_t k = 0; k < c.pairs->size(); ++k)
      if (c.pair_slots->stiffness[k] > 0.0) deg[c.pairs->first[k]] += 1.0, deg[c.pairs->second[k]] += 1.0;
  if (c.wall_pairs)
    for (std::size_t k = 0; k < c.wall_pairs->size(); ++k)
      if (c.wall_slots->stiffness[k] > 0.0) deg[c.wall_pairs->particle[k]] += 1.0;
  for (auto& d : deg) d = std::max(d, 1.0);
  return deg;
}

bool any_contact(const ContactState& c) {
  if (c.pairs)
    for (double k : c.pair_slots->stiffness)
      if (k > 0.0) return true;
  if (c.wall_pairs)
    for (double k : c.wall_slots->stiffness)
      if (k > 0.0) return true;
  return false;
}

struct Worst {
  double eig = 0.0;
  std::string what;
  void offer(double e, const char* kind, std::size_t index, const char* mode) {
    if (e > eig) eig = e, what = fmt::format("{} {} ({})", kind, index, mode);
  }
};
}  // namespace

TimeStepEstimate estimate_time_step(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                                    const ContactState& c) {
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  const std::vector<double> deg = interaction_counts(s, c);
  auto inv_m = [&](std::uint32_t i) { return deg[i] / p.mass[i]; };
  auto inv_i = [&](std::uint32_t i) { return deg[i] / p.inertia[i]; };

  TimeStepEstimate est;
  est.axial_weight.resize(b.size());
  Worst worst;
  for (std::size_t q = 0; q < b.size(); ++q) {
    const std::uint32_t i = b.first[q], j = b.second[q];
    const double wm = inv_m(i) + inv_m(j), wi = inv_i(i) + inv_i(j);
    est.axial_weight[q] = wm;
    if (b.status[q] == BondStatus::broken) continue;
    const double half = 0.5 * b.length0[q];
    worst.offer(ratio[static_cast<int>(b.status[q])] * k.normal[q] * wm, "bond", q, "axial");
    worst.offer(k.shear[q] * (wm + half * half * wi) + k.bending[q] * wi, "bond", q, "shear/bending");
    worst.offer(k.torsion[q] * wi, "bond", q, "torsion");
  }
  auto tangential_ratio = [](double e1, double n1, double e2, double n2) {
    return 4.0 * effective_shear(e1, n1, e2, n2) / effective_youngs(e1, n1, e2, n2);
  };
  if (c.pairs) {
    for (std::size_t q = 0; q < c.pairs->size(); ++q) {
      const double kn = c.pair_slots->stiffness[q];
      if (kn <= 0.0) continue;
      const std::uint32_t i = c.pairs->first[q], j = c.pairs->second[q];
      const double kt = kn * tangential_ratio(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
      const double wm = inv_m(i) + inv_m(j);
      worst.offer(kn * wm, "contact", q, "normal");
      worst.offer(kt * (wm + p.radius[i] * p.radius[i] * inv_i(i) + p.radius[j] * p.radius[j] * inv_i(j)),
                  "contact", q, "tangential");
    }
  }
  if (c.wall_pairs) {
    for (std::size_t q = 0; q < c.wall_pairs->size(); ++q) {
      const double kn = c.wall_slots->stiffness[q];
      if (kn <= 0.0) continue;
      const std::uint32_t i = c.wall_pairs->particle[q];
      const Wall& w = s.walls[c.wall_pairs->wall[q]];
      const double kt = kn * tangential_ratio(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson);
      worst.offer(kn * inv_m(i), "wall contact", q, "normal");
      worst.offer(kt * (inv_m(i) + p.radius[i] * p.radius[i] * inv_i(i)), "wall contact", q, "tangential");
    }
  }

  est.bound = worst.eig > 0.0 ? 2.0 / std::sqrt(worst.eig) : std::numeric_limits<double>::infinity();
  est.dt = s.solver.time_step_safety * est.bound;
  est.limited_by = worst.what;
  // The Rayleigh bound applies while contacts exist: a scene whose particles do not touch runs with the same step
  // whether contacts are switched on or off.
  const bool contacts_on = s.effects.particle_contacts || (s.effects.wall_contacts && !s.walls.empty());
  if (any_contact(c) || (contacts_on && !std::isfinite(est.dt))) {
    double tr = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i)
      tr = std::min(tr, rayleigh_time(p.radius[i], p.mass[i], p.youngs_modulus[i], p.poisson[i]));
    est.rayleigh = tr;
    if (s.solver.rayleigh_fraction * tr < est.dt) {
      est.dt = s.solver.rayleigh_fraction * tr;
      est.limited_by = "Rayleigh time";
    }
  }
  if (s.solver.max_time_step < est.dt) {
    est.dt = s.solver.max_time_step;
    est.limited_by = "max_time_step";
  }
  if (!std::isfinite(est.dt) || est.dt <= 0.0)
    throw std::runtime_error("time step: the scene has no interaction that sets a time step (no bonds or contacts)");
  return est;
}

}  // namespace aerobpm
