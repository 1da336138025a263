#include "kernel/simulation.hpp"

#include "kernel/parallel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace aerobpm {

namespace {
// Carries the tangential spring history of pairs that survive a Verlet rebuild. Both lists are sorted by key.
template <class KeyA, class KeyB>
std::vector<Vec3> carry_history(const KeyA& old_a, const KeyB& old_b, const std::vector<Vec3>& old_spring,
                                const KeyA& new_a, const KeyB& new_b) {
  std::vector<Vec3> out(new_a.size(), Vec3::Zero());
  std::size_t o = 0;
  for (std::size_t k = 0; k < new_a.size(); ++k) {
    const auto key = std::make_pair(new_a[k], new_b[k]);
    while (o < old_a.size() && std::make_pair(old_a[o], old_b[o]) < key) ++o;
    if (o < old_a.size() && std::make_pair(old_a[o], old_b[o]) == key) out[k] = old_spring[o];
  }
  return out;
}

void damp_cundall(Vec3& f, const Vec3& v, double lambda) {
  for (int c = 0; c < 3; ++c)
    if (v[c] != 0.0) f[c] -= lambda * std::abs(f[c]) * (v[c] > 0.0 ? 1.0 : -1.0);
}

const char* status_name(BondStatus s) {
  switch (s) {
    case BondStatus::intact: return "intact";
    case BondStatus::collapsed: return "collapsed";
    case BondStatus::broken: return "broken";
  }
  return "?";
}
}  // namespace

std::string Effects::describe() const {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (on) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(particle_contacts, "particle contacts");
  add(wall_contacts, "wall contacts");
  add(rolling_resistance && (particle_contacts || wall_contacts), "rolling resistance");
  add(tensile_breakage, "tensile breakage");
  add(gravity, "gravity");
  add(damping, "local damping");
  return s.empty() ? "bonds only" : "bonds, " + s;
}

Simulation::Simulation(Scene scene) : scene_(std::move(scene)) {
  validate();
  const Particles& p = scene_.particles;
  double r_min = std::numeric_limits<double>::infinity();
  for (double r : p.radius) r_min = std::min(r_min, r), r_max_ = std::max(r_max_, r);
  skin_ = scene_.solver.skin_ratio * (p.size() ? r_min : 1.0);
  const double gap = scene_.solver.contact_gap_ratio * (p.size() ? r_min : 1.0);
  contact_gap_ = scene_.effects.particle_contacts && gap > 0.0 && gap < skin_ ? gap : 0.0;
  stiffness_.compute(scene_.bonds);
  bond_slots_.resize(scene_.bonds.size());
  build_bond_incidence();
  rebuild_neighbors();
  compute_forces(0.0);
  gather(false);
  update_time_step();
}

void Simulation::validate() const {
  const Particles& p = scene_.particles;
  const std::size_t n = p.size();
  for (auto* v : {&p.mass, &p.inertia, &p.youngs_modulus, &p.poisson})
    if (v->size() != n) throw SimulationError("scene: particle arrays have different lengths");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0) || !(p.inertia[i] > 0.0) || !(p.youngs_modulus[i] > 0.0))
      throw SimulationError(fmt::format("scene: particle {} needs radius, mass, inertia and E > 0", i));
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.angular_velocity[i].allFinite())
      throw SimulationError(fmt::format("scene: particle {} has a non-finite position or velocity", i));
  }
  const Bonds& b = scene_.bonds;
  for (std::size_t q = 0; q < b.size(); ++q) {
    if (b.first[q] >= n || b.second[q] >= n || b.first[q] >= b.second[q])
      throw SimulationError(fmt::format("scene: bond {} joins particles {} and {} (need first < second < {})", q,
                                        b.first[q], b.second[q], n));
    if (!(b.length0[q] > 0.0) || !(b.radius[q] > 0.0) || !(b.youngs_modulus[q] > 0.0))
      throw SimulationError(fmt::format("scene: bond {} needs L0, radius and E > 0", q));
  }
}

void Simulation::build_bond_incidence() {
  const Bonds& b = scene_.bonds;
  const std::size_t n = scene_.particles.size();
  bond_start_.assign(n + 1, 0);
  for (std::size_t q = 0; q < b.size(); ++q) ++bond_start_[b.first[q] + 1], ++bond_start_[b.second[q] + 1];
  for (std::size_t i = 0; i < n; ++i) bond_start_[i + 1] += bond_start_[i];
  bond_entries_.resize(2 * b.size());
  std::vector<std::uint32_t> fill(bond_start_.begin(), bond_start_.end() - 1);
  for (std::uint32_t q = 0; q < b.size(); ++q) {
    bond_entries_[fill[b.first[q]]++] = q << 1;
    bond_entries_[fill[b.second[q]]++] = (q << 1) | 1u;
  }
}

void Simulation::rebuild_neighbors() {
  const Particles& p = scene_.particles;
  if (scene_.effects.particle_contacts) {
    PairList fresh;
    build_pair_list(p.position, p.radius, skin_, grid_, fresh);
    if (contact_gap_ > 0.0) {
      verlet_ = std::move(fresh);
      verlet_constants_.compute(verlet_, p);
      refresh_contact_list();
    } else {
      pair_springs_ = carry_history(pairs_.first, pairs_.second, pair_springs_, fresh.first, fresh.second);
      pairs_ = std::move(fresh);
      pair_constants_.compute(pairs_, p);
      pair_slots_.resize(pairs_.size(), true);
    }
    verlet_drift_.reset(p.position);
    verlet_moved2_ = verlet_residual2_ = 0.0;
  }
  rebuild_wall_list();
  ++neighbor_builds_;
}

void Simulation::rebuild_wall_list() {
  if (!wall_contacts_on()) return;
  const Particles& p = scene_.particles;
  WallPairList fresh;
  build_wall_pair_list(p.position, p.radius, scene_.walls, skin_, fresh);
  wall_springs_ = carry_history(wall_pairs_.particle, wall_pairs_.wall, wall_springs_, fresh.particle, fresh.wall);
  wall_pairs_ = std::move(fresh);
  wall_slots_.resize(wall_pairs_.size(), false);
  wall_reference_ = p.position;
  reference_wall_points_.clear();
  for (const auto& w : scene_.walls) reference_wall_points_.push_back(w.point);
  wall_moved2_ = 0.0;
}

// Neighbours move almost together in a compression: the Verlet and contact lists are kept while the motion apart
// from a common affine one stays within their margins (list_drift.hpp); the wall list, cheap to rebuild, on the
// plain test (a particle next to the punch moves with it, but one that is not must not reach it unseen).
void Simulation::update_lists() {
  const bool pairs = scene_.effects.particle_contacts;
  const bool walls = wall_contacts_on();
  const bool walls_stale = walls && 4.0 * wall_moved2_ > skin_ * skin_;
  if ((pairs && !verlet_drift_.holds(verlet_moved2_, verlet_residual2_, skin_, r_max_)) || (!pairs && walls_stale)) {
    rebuild_neighbors();
    return;
  }
  if (walls_stale) rebuild_wall_list();
  if (contact_gap_ > 0.0 && !contact_drift_.holds(contact_moved2_, contact_residual2_, contact_gap_, r_max_))
    refresh_contact_list();
}

// The contact list is the part of the Verlet list within the gap; a pair outside it cannot touch while the drift
// test holds with the gap (list_drift.hpp), and then the list is refreshed (no cell grid: one pass over the
// Verlet list).
// The pairs keep the Verlet list's order, so the sums of the gather, and every result, are those of a run on
// the whole Verlet list bit for bit (pairs that do not touch add nothing there).
void Simulation::refresh_contact_list() {
  const Particles& p = scene_.particles;
  // Into the previous list's memory (swapped back below): a run refreshes thousands of times.
  PairList& fresh = contact_scratch_;
  filter_pair_list(verlet_, p.position, p.radius, contact_gap_, fresh, contact_from_);
  pair_springs_ = carry_history(pairs_.first, pairs_.second, pair_springs_, fresh.first, fresh.second);
  std::swap(pairs_, fresh);
  pair_constants_.select(verlet_constants_, contact_from_);
  pair_slots_.resize(pairs_.size(), true);
  contact_drift_.reset(p.position);
  contact_moved2_ = contact_residual2_ = 0.0;
  ++contact_refreshes_;
}

void Simulation::kick_and_drift() {
  Particles& p = scene_.particles;
  const std::size_t n = p.size();
  const double dt = dt_, h = 0.5 * dt_;
  const double limit = scene_.solver.max_step_displacement_ratio;
  const bool pairs = scene_.effects.particle_contacts, contact_list = contact_gap_ > 0.0;
  const bool walls = wall_contacts_on();
  // The affine motions are fitted to the positions before this drift: any A keeps the lists' tests rigorous.
  if (pairs) verlet_drift_.fit(p.position);
  if (contact_list) contact_drift_.fit(p.position);
  double v_moved = 0.0, v_res = 0.0, c_moved = 0.0, c_res = 0.0, w_moved = 0.0;
  std::uint32_t bad = std::numeric_limits<std::uint32_t>::max();
#pragma omp parallel for schedule(static) if (n > kParallelThreshold) \
    reduction(max : v_moved, v_res, c_moved, c_res, w_moved) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.prescribed[i]) {
      p.velocity[i] += (h / p.mass[i]) * p.force[i];
      p.angular_velocity[i] += (h / p.inertia[i]) * p.moment[i];
    }
    const Vec3 dx = dt * p.velocity[i];
    // Written to catch NaN too: a step longer than a fraction of the radius means the run has gone unstable.
    const double lim = limit * p.radius[i];
    if (!(dx.squaredNorm() <= lim * lim) || !p.angular_velocity[i].allFinite())
      bad = std::min(bad, static_cast<std::uint32_t>(i));
    p.position[i] += dx;
    const Vec3& x = p.position[i];
    if (pairs) {
      v_moved = std::max(v_moved, verlet_drift_.displacement2(i, x));
      v_res = std::max(v_res, verlet_drift_.residual2(i, x));
    }
    if (contact_list) {
      c_moved = std::max(c_moved, contact_drift_.displacement2(i, x));
      c_res = std::max(c_res, contact_drift_.residual2(i, x));
    }
    if (walls) w_moved = std::max(w_moved, (x - wall_reference_[i]).squaredNorm());
  }
  if (bad != std::numeric_limits<std::uint32_t>::max()) report_instability(bad);
  for (std::size_t k = 0; k < scene_.walls.size(); ++k) {
    Wall& w = scene_.walls[k];
    w.point += dt * w.velocity;
    if (walls) w_moved = std::max(w_moved, (w.point - reference_wall_points_[k]).squaredNorm());
  }
  verlet_moved2_ = v_moved, verlet_residual2_ = v_res, contact_moved2_ = c_moved, contact_residual2_ = c_res;
  wall_moved2_ = w_moved;
}

BondPassResult Simulation::compute_forces(double dt) {
  const Effects& fx = scene_.effects;
  // The law is copied (by value): a local the bond loop can keep in registers.
  BondPassResult res = std::visit(
      [&](auto law) {
        using Law = decltype(law);
        // State changes are counted here; follow_state_changes() bounds the step they need.
        auto run = [&]<bool Breakage>() {
          return compute_bond_forces<Law, Breakage>(law, scene_.bonds, stiffness_, scene_.particles, dt,
                                                    scene_.break_strain, nullptr, bond_slots_);
        };
        return fx.tensile_breakage ? run.template operator()<true>() : run.template operator()<false>();
      },
      scene_.bond_law);
  const ContactLaw& law = scene_.contact_law;
  if (fx.particle_contacts) {
    if (fx.rolling_resistance)
      compute_pair_forces<true>(law, pairs_, pair_constants_, scene_.particles, dt, pair_springs_, pair_slots_);
    else
      compute_pair_forces<false>(law, pairs_, pair_constants_, scene_.particles, dt, pair_springs_, pair_slots_);
  }
  if (wall_contacts_on()) {
    if (fx.rolling_resistance)
      compute_wall_forces<true>(law, wall_pairs_, scene_.walls, scene_.particles, dt, wall_springs_, wall_slots_);
    else
      compute_wall_forces<false>(law, wall_pairs_, scene_.walls, scene_.particles, dt, wall_springs_, wall_slots_);
  }
  return res;
}

// `kick`: the half kick that ends a step is done here too, from the force just summed (the same numbers as a
// pass of its own, without another pass over the particles).
void Simulation::gather(bool kick) {
  Particles& p = scene_.particles;
  const std::size_t n = p.size();
  const Effects& fx = scene_.effects;
  const bool contacts = fx.particle_contacts, walls = wall_contacts_on();
  const Vec3 g = scene_.gravity;
  const double lambda = scene_.solver.local_damping, h = 0.5 * dt_;
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero(), m = Vec3::Zero();
    for (std::uint32_t e = bond_start_[i]; e < bond_start_[i + 1]; ++e) {
      const std::uint32_t q = bond_entries_[e] >> 1;
      if (bond_entries_[e] & 1u) {
        f += bond_slots_.force[q];
        m += bond_slots_.moment_second[q];
      } else {
        f -= bond_slots_.force[q];
        m += bond_slots_.moment_first[q];
      }
    }
    if (contacts) {
      for (std::uint32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
        f -= pair_slots_.force[k];
        m += pair_slots_.moment_first[k];
      }
      for (std::uint32_t e = pairs_.by_second_start[i]; e < pairs_.by_second_start[i + 1]; ++e) {
        const std::uint32_t k = pairs_.by_second[e];
        f += pair_slots_.force[k];
        m += pair_slots_.moment_second[k];
      }
    }
    if (walls) {
      for (std::uint32_t k = wall_pairs_.start[i]; k < wall_pairs_.start[i + 1]; ++k) {
        f += wall_slots_.force[k];
        m += wall_slots_.moment_second[k];
      }
    }
    if (fx.gravity) f += p.mass[i] * g;
    if (fx.damping) {
      damp_cundall(f, p.velocity[i], lambda);
      damp_cundall(m, p.angular_velocity[i], lambda);
    }
    p.force[i] = f;
    p.moment[i] = m;
    if (kick && !p.prescribed[i]) {
      p.velocity[i] += (h / p.mass[i]) * f;
      p.angular_velocity[i] += (h / p.inertia[i]) * m;
    }
  }
  // Wall totals: a serial sum in list order (deterministic, and the lists are short).
  for (auto& w : scene_.walls) w.force.setZero();
  if (walls)
    for (std::size_t k = 0; k < wall_pairs_.size(); ++k) scene_.walls[wall_pairs_.wall[k]].force -= wall_slots_.force[k];
}

void Simulation::step() {
  kick_and_drift();
  update_lists();
  const BondPassResult res = compute_forces(dt_);
  gather(true);
  time_ += dt_;
  ++steps_;
  // New time steps take effect from the next step on (velocity Verlet allows a change between steps).
  if (res.status_changes > 0) follow_state_changes();
  if (scene_.solver.time_step_interval > 0 && steps_ % scene_.solver.time_step_interval == 0) update_time_step();
}

void Simulation::advance(std::uint64_t steps) {
  for (std::uint64_t s = 0; s < steps; ++s) step();
}

std::array<double, 3> Simulation::status_ratios() const { return status_stiffness_ratios(scene_.bond_law); }

ContactState Simulation::contact_state() const {
  ContactState c;
  if (scene_.effects.particle_contacts) c.pairs = &pairs_, c.pair_slots = &pair_slots_;
  if (wall_contacts_on()) c.wall_pairs = &wall_pairs_, c.wall_slots = &wall_slots_;
  return c;
}

void Simulation::update_time_step() {
  estimate_time_step(scene_, stiffness_, status_ratios(), contact_state(), estimate_);
  status_seen_ = scene_.bonds.status;
  dt_ = estimate_.dt;
}

void Simulation::follow_state_changes() {
  const Bonds& b = scene_.bonds;
  const Particles& p = scene_.particles;
  const ElementBound element(scene_, stiffness_, status_ratios());
  MassSplit& split = estimate_.split;
  touched_.clear();
  // Serial and in bond order, so that the split's sums are the same for any thread count.
  for (std::size_t q = 0; q < b.size(); ++q) {
    const BondStatus was = status_seen_[q], now = b.status[q];
    if (was == now) continue;
    const double dw = element.bond_translational(q, now) - element.bond_translational(q, was);
    const double dr = element.bond_rotational(q, now) - element.bond_rotational(q, was);
    for (const std::uint32_t i : {b.first[q], b.second[q]}) {
      split.translational[i] += dw / p.mass[i];
      split.rotational[i] += dr / p.inertia[i];
      touched_.push_back(i);
    }
    status_seen_[q] = now;
  }
  // Every interaction of a touched particle: its share of that particle's mass changed.
  double eig = 0.0;
  const ContactState c = contact_state();
  for (const std::uint32_t i : touched_) {
    for (std::uint32_t e = bond_start_[i]; e < bond_start_[i + 1]; ++e)
      eig = std::max(eig, element.bond(split, bond_entries_[e] >> 1));
    if (c.pairs) {
      for (std::uint32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k)
        if (pair_slots_.stiffness[k] > 0.0) eig = std::max(eig, element.pair(split, pairs_, pair_slots_.stiffness[k], k));
      for (std::uint32_t e = pairs_.by_second_start[i]; e < pairs_.by_second_start[i + 1]; ++e) {
        const std::uint32_t k = pairs_.by_second[e];
        if (pair_slots_.stiffness[k] > 0.0) eig = std::max(eig, element.pair(split, pairs_, pair_slots_.stiffness[k], k));
      }
    }
    if (c.wall_pairs)
      for (std::uint32_t k = wall_pairs_.start[i]; k < wall_pairs_.start[i + 1]; ++k)
        if (wall_slots_.stiffness[k] > 0.0)
          eig = std::max(eig, element.wall(split, wall_pairs_, wall_slots_.stiffness[k], k));
  }
  estimate_.eigenvalue = std::max(estimate_.eigenvalue, eig);
  const double bound = stable_step(estimate_.amplification * estimate_.eigenvalue);
  if (bound < estimate_.bound) {
    estimate_.bound = bound;
    estimate_.limited_by = "a bond that changed state";
    dt_ = estimate_.dt = std::min(dt_, scene_.solver.time_step_safety * estimate_.bound);
  }
}

std::size_t Simulation::count_bonds(BondStatus s) const {
  return static_cast<std::size_t>(std::count(scene_.bonds.status.begin(), scene_.bonds.status.end(), s));
}

std::size_t Simulation::active_contacts() const {
  std::size_t n = 0;
  for (double k : pair_slots_.stiffness) n += k > 0.0;
  for (double k : wall_slots_.stiffness) n += k > 0.0;
  return n;
}

Energy Simulation::energy() const {
  Energy e = kinetic_energy(scene_.particles);
  const Energy b = bond_energy(scene_, stiffness_);
  e.bond_normal = b.bond_normal, e.bond_shear = b.bond_shear;
  e.bond_bending = b.bond_bending, e.bond_torsion = b.bond_torsion;
  const Energy c = contact_energy(scene_, pairs_, pair_springs_, wall_pairs_, wall_springs_);
  e.contact_normal = c.contact_normal, e.contact_tangential = c.contact_tangential;
  return e;
}

void Simulation::report_instability(std::uint32_t i) const {
  const Particles& p = scene_.particles;
  std::string culprit;
  double worst = -1.0;
  for (std::uint32_t e = bond_start_[i]; e < bond_start_[i + 1]; ++e) {
    const std::uint32_t q = bond_entries_[e] >> 1;
    const double f = bond_slots_.force[q].norm();
    if (!std::isfinite(f) || f > worst) {
      worst = std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
      const Bonds& b = scene_.bonds;
      const double len = (p.position[b.second[q]] - p.position[b.first[q]]).norm();
      culprit = fmt::format("; largest force on it from bond {} (particles {}-{}, {}, strain {:.4g}, |F| = {:.4g} N)", q,
                            b.first[q], b.second[q], status_name(b.status[q]), len / b.length0[q] - 1.0, f);
    }
  }
  // A squeezed contact can be the cause as well as a bond.
  const auto offer_contact = [&](std::uint32_t k, std::uint32_t other) {
    const double f = pair_slots_.force[k].norm();
    if (std::isfinite(f) && f <= worst) return;
    worst = std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
    const double gap = (p.position[other] - p.position[i]).norm() - p.radius[i] - p.radius[other];
    culprit = fmt::format("; largest force on it from its contact with particle {} (overlap {:.4g} m, |F| = {:.4g} N)",
                          other, -gap, f);
  };
  if (scene_.effects.particle_contacts) {
    for (std::uint32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) offer_contact(k, pairs_.second[k]);
    for (std::uint32_t e = pairs_.by_second_start[i]; e < pairs_.by_second_start[i + 1]; ++e)
      offer_contact(pairs_.by_second[e], pairs_.first[pairs_.by_second[e]]);
  }
  throw SimulationError(fmt::format(
      "unstable run at step {} (t = {:.6g} s, dt = {:.4g} s): particle {} at ({:.4g}, {:.4g}, {:.4g}) m moves "
      "{:.4g} m in one step with radius {:.4g} m, |v| = {:.4g} m/s{}. Lower solver.time_step_safety or check the "
      "scene's inputs.",
      steps_ + 1, time_ + dt_, dt_, i, p.position[i].x(), p.position[i].y(), p.position[i].z(),
      (dt_ * p.velocity[i]).norm(), p.radius[i], p.velocity[i].norm(), culprit));
}

}  // namespace aerobpm
