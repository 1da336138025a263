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
bool any_contact(const ContactState& c) {
  if (c.pairs)
    for (double k : c.pair_slots->stiffness)
      if (k > 0.0) return true;
  if (c.wall_pairs)
    for (double k : c.wall_slots->stiffness)
      if (k > 0.0) return true;
  return false;
}

// The larger of two modes, and its name.
double larger(double a, const char* name_a, double b, const char* name_b, const char** mode) {
  if (mode) *mode = a >= b ? name_a : name_b;
  return std::max(a, b);
}
}  // namespace

double ElementBound::bond_translational(std::size_t q, BondStatus s) const {
  (void)q;
  return s == BondStatus::broken ? 0.0 : ratio_[static_cast<int>(s)];
}

double ElementBound::bond_rotational(std::size_t q, BondStatus s) const {
  (void)q;
  return s == BondStatus::broken ? 0.0 : 1.0;
}

MassSplit ElementBound::split(const ContactState& c) const {
  const Particles& p = s_.particles;
  const Bonds& b = s_.bonds;
  MassSplit m;
  std::vector<double>& t = m.translational;
  std::vector<double>& r = m.rotational;
  t.assign(p.size(), 0.0), r.assign(p.size(), 0.0);
  for (std::size_t q = 0; q < b.size(); ++q) {
    if (b.status[q] == BondStatus::broken) continue;
    const double wt = bond_translational(q, b.status[q]);
    t[b.first[q]] += wt, t[b.second[q]] += wt;
    r[b.first[q]] += 1.0, r[b.second[q]] += 1.0;
  }
  if (c.pairs)
    for (std::size_t k = 0; k < c.pairs->size(); ++k)
      if (c.pair_slots->stiffness[k] > 0.0) {
        const std::uint32_t i = c.pairs->first[k], j = c.pairs->second[k];
        t[i] += 1.0, t[j] += 1.0, r[i] += 1.0, r[j] += 1.0;
      }
  if (c.wall_pairs)
    for (std::size_t k = 0; k < c.wall_pairs->size(); ++k)
      if (c.wall_slots->stiffness[k] > 0.0) t[c.wall_pairs->particle[k]] += 1.0, r[c.wall_pairs->particle[k]] += 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // A particle without interactions is in no element; 1 keeps its entries finite.
    t[i] = std::max(t[i], 1.0) / p.mass[i];
    r[i] = std::max(r[i], 1.0) / p.inertia[i];
  }
  return m;
}

double ElementBound::bond(const MassSplit& m, std::size_t q, const char** mode) const {
  const Bonds& b = s_.bonds;
  const BondStatus s = b.status[q];
  if (s == BondStatus::broken) return 0.0;
  const std::uint32_t i = b.first[q], j = b.second[q];
  const double ratio = ratio_[static_cast<int>(s)];
  // 1 / m_i' + 1 / m_j' and 1 / I_i' + 1 / I_j' of this bond's shares (weight ratio of m, weight 1 of I).
  const double wm = m.translational[i] / ratio + m.translational[j] / ratio;
  const double wi = m.rotational[i] + m.rotational[j];
  const double half = 0.5 * b.length0[q];
  const double axial = ratio * k_.normal[q] * wm;
  const double shear = k_.shear[q] * (wm + half * half * wi) + k_.bending[q] * wi;
  const double torsion = k_.torsion[q] * wi;
  const double e = std::max({axial, shear, torsion});
  if (mode) *mode = e == axial ? "axial" : e == shear ? "shear/bending" : "torsion";
  return e;
}

double ElementBound::pair(const MassSplit& m, const PairList& pairs, double kn, std::size_t k, const char** mode) const {
  const Particles& p = s_.particles;
  const std::uint32_t i = pairs.first[k], j = pairs.second[k];
  const double kt =
      kn * tangential_stiffness_ratio(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
  const double wm = m.translational[i] + m.translational[j];
  return larger(kn * wm, "normal",
                kt * (wm + p.radius[i] * p.radius[i] * m.rotational[i] + p.radius[j] * p.radius[j] * m.rotational[j]),
                "tangential", mode);
}

double ElementBound::wall(const MassSplit& m, const WallPairList& walls, double kn, std::size_t k,
                          const char** mode) const {
  const Particles& p = s_.particles;
  const std::uint32_t i = walls.particle[k];
  const Wall& w = s_.walls[walls.wall[k]];
  const double kt = kn * tangential_stiffness_ratio(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson);
  return larger(kn * m.translational[i], "normal",
                kt * (m.translational[i] + p.radius[i] * p.radius[i] * m.rotational[i]), "tangential", mode);
}

double stable_step(double eigenvalue) {
  return eigenvalue > 0.0 ? 2.0 / std::sqrt(eigenvalue) : std::numeric_limits<double>::infinity();
}

double local_damping_amplification(const Scene& s) {
  return s.effects.damping ? 1.0 + s.solver.local_damping : 1.0;
}

TimeStepEstimate estimate_time_step(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                                    const ContactState& c) {
  TimeStepEstimate est;
  estimate_time_step(s, k, ratio, c, est);
  return est;
}

void estimate_time_step(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                        const ContactState& c, TimeStepEstimate& est) {
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  const ElementBound element(s, k, ratio);
  est.split = element.split(c);
  est.limited_by.clear();
  est.rayleigh = 0.0;
  // The largest eigenvalue and where it is; the name is formatted once at the end.
  double worst = 0.0;
  const char* kind = "";
  std::size_t index = 0;
  auto offer = [&](double e, const char* what, std::size_t at) {
    if (e > worst) worst = e, kind = what, index = at;
  };
  for (std::size_t q = 0; q < b.size(); ++q) offer(element.bond(est.split, q), "bond", q);
  if (c.pairs)
    for (std::size_t q = 0; q < c.pairs->size(); ++q) {
      const double kn = c.pair_slots->stiffness[q];
      if (kn > 0.0) offer(element.pair(est.split, *c.pairs, kn, q), "contact", q);
    }
  if (c.wall_pairs)
    for (std::size_t q = 0; q < c.wall_pairs->size(); ++q) {
      const double kn = c.wall_slots->stiffness[q];
      if (kn > 0.0) offer(element.wall(est.split, *c.wall_pairs, kn, q), "wall contact", q);
    }
  if (worst > 0.0) {
    const char* mode = "";
    const std::string_view what = kind;
    if (what == "bond") element.bond(est.split, index, &mode);
    else if (what == "contact") element.pair(est.split, *c.pairs, c.pair_slots->stiffness[index], index, &mode);
    else element.wall(est.split, *c.wall_pairs, c.wall_slots->stiffness[index], index, &mode);
    est.limited_by = fmt::format("{} {} ({})", kind, index, mode);
  }
  est.eigenvalue = worst;
  est.amplification = local_damping_amplification(s);
  est.bound = stable_step(est.amplification * worst);
  est.dt = s.solver.time_step_safety * est.bound;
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
}

}  // namespace aerobpm
