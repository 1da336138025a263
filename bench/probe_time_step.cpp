// Diagnostic, not a benchmark: the time-step bounds along the loading of a compression config's first specimen,
// all evaluated on the same states (docs/performance.md, "The time step"). Prints every `strain_every`:
//   dt_used        the step the kernel uses (safety applied)
//   bound_split    its bound, 2 / sqrt(largest element eigenvalue), mass shared by stiffness ratio (time_step.hpp)
//   bound_even     the bound of the previous kernel: each particle's mass split evenly among its interactions
//   bound_slack    bound_split with every collapsed bond that is not in tension (c >= c_max) counted as intact
//   steps_split, steps_even   the steps the loading would have taken so far at safety * each bound
// and below each line, on the same state: the element bound alone, the row-sum bound after 0-16 power steps
// (undamped, kernel/row_sum_bound.hpp) and a lower bound on the exact limit (300 power iterations on K itself).
// The punch moves at the config's speed with the ramp (no slow start), so the states are close to the experiment's.
// With PROBE_TIME set it prints instead the cost of one estimate of the first state for each power-step setting.
//   probe_time_step CONFIG [strain_every]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "experiments/compression.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/model.hpp"
#include "experiments/specimen_source.hpp"
#include "io/config.hpp"

using namespace aerobpm;

namespace {
// The previous kernel's element bound: mass / number of active interactions (bonds, touching pairs and walls).
double even_split_bound(const Simulation& sim, const std::array<double, 3>& ratio, const BondStiffness& k) {
  const Scene& s = sim.scene();
  const Particles& p = s.particles;
  const Bonds& b = s.bonds;
  const PairList& pl = sim.pairs();
  const WallPairList& wl = sim.wall_pairs();
  const ContactSlots& ps = sim.pair_slots();
  const ContactSlots& ws = sim.wall_slots();
  std::vector<double> deg(p.size(), 0.0);
  for (std::size_t q = 0; q < b.size(); ++q)
    if (b.status[q] != BondStatus::broken) deg[b.first[q]] += 1, deg[b.second[q]] += 1;
  for (std::size_t q = 0; q < ps.stiffness.size(); ++q)
    if (ps.stiffness[q] > 0) deg[pl.first[q]] += 1, deg[pl.second[q]] += 1;
  for (std::size_t q = 0; q < ws.stiffness.size(); ++q)
    if (ws.stiffness[q] > 0) deg[wl.particle[q]] += 1;
  for (auto& d : deg) d = std::max(d, 1.0);
  double worst = 0;
  for (std::size_t q = 0; q < b.size(); ++q) {
    if (b.status[q] == BondStatus::broken) continue;
    const auto i = b.first[q], j = b.second[q];
    const double wm = deg[i] / p.mass[i] + deg[j] / p.mass[j], wi = deg[i] / p.inertia[i] + deg[j] / p.inertia[j];
    const double half = 0.5 * b.length0[q];
    worst = std::max({worst, ratio[int(b.status[q])] * k.normal[q] * wm,
                      k.shear[q] * (wm + half * half * wi) + k.bending[q] * wi, k.torsion[q] * wi});
  }
  auto tr = [](double e1, double n1, double e2, double n2) {
    return 4.0 * effective_shear(e1, n1, e2, n2) / effective_youngs(e1, n1, e2, n2);
  };
  for (std::size_t q = 0; q < ps.stiffness.size(); ++q) {
    const double kn = ps.stiffness[q];
    if (kn <= 0) continue;
    const auto i = pl.first[q], j = pl.second[q];
    const double kt = kn * tr(p.youngs_modulus[i], p.poisson[i], p.youngs_modulus[j], p.poisson[j]);
    const double wm = deg[i] / p.mass[i] + deg[j] / p.mass[j];
    worst = std::max({worst, kn * wm,
                      kt * (wm + p.radius[i] * p.radius[i] * deg[i] / p.inertia[i] +
                            p.radius[j] * p.radius[j] * deg[j] / p.inertia[j])});
  }
  for (std::size_t q = 0; q < ws.stiffness.size(); ++q) {
    const double kn = ws.stiffness[q];
    if (kn <= 0) continue;
    const auto i = wl.particle[q];
    const Wall& w = s.walls[wl.wall[q]];
    const double kt = kn * tr(p.youngs_modulus[i], p.poisson[i], w.youngs_modulus, w.poisson);
    worst = std::max({worst, kn * deg[i] / p.mass[i],
                      kt * (deg[i] / p.mass[i] + p.radius[i] * p.radius[i] * deg[i] / p.inertia[i])});
  }
  return 2.0 / std::sqrt(worst);
}

// A lower bound on the largest eigenvalue of M^-1 K: the Rayleigh quotient after `iterations` power steps on
// M^-1/2 K M^-1/2 (positive semi-definite, so its dominant eigenvalue is the largest), from a fixed start.
double power_estimate(const Scene& s, const BondStiffness& k, const std::array<double, 3>& ratio,
                      const ContactState& c, int iterations) {
  const AssembledStiffness K(s, k, ratio, c);
  const std::size_t n = K.dofs();
  std::vector<double> scale(n), x(n), z(n), y(n);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t d = 0; d < 3; ++d)
      scale[kDofs * i + d] = 1.0 / std::sqrt(s.particles.mass[i]),
      scale[kDofs * i + 3 + d] = 1.0 / std::sqrt(s.particles.inertia[i]);
  std::uint64_t state = 12345;
  for (auto& v : x) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    v = double(state >> 11) * 0x1p-53 - 0.5;
  }
  double rq = 0.0;
  for (int it = 0; it < iterations; ++it) {
    double norm = 0.0;
    for (double v : x) norm += v * v;
    norm = std::sqrt(norm);
    for (std::size_t r = 0; r < n; ++r) x[r] /= norm, z[r] = scale[r] * x[r];
    K.multiply(z, y, false);
    rq = 0.0;
    for (std::size_t r = 0; r < n; ++r) y[r] *= scale[r], rq += x[r] * y[r];
    x = y;
  }
  return rq;
}

ContactState contacts_of(const Simulation& sim) {
  ContactState c;
  c.pairs = &sim.pairs(), c.pair_slots = &sim.pair_slots();
  c.wall_pairs = &sim.wall_pairs(), c.wall_slots = &sim.wall_slots();
  return c;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: probe_time_step CONFIG [strain_every]\n");
    return 2;
  }
  const std::string path = argv[1];
  const double every = argc > 2 ? std::atof(argv[2]) : 0.02;
  const ConfigTable root = ConfigTable::load(path);
  SpecimenSource src = read_specimen_source(root, folder_of(path));
  if (src.seeds.size() > 1) src.seeds.resize(1);
  if (src.files.size() > 1) src.files.resize(1);
  const std::vector<Specimen> sp = make_specimens(src);
  const ModelSpec model = read_model(root);
  const CompressionSpec spec = read_compression_spec(root);
  double height = 0, top = 0;
  Simulation sim(compression_scene(sp[0], model, spec, height, top));
  const std::array<double, 3> ratio = status_stiffness_ratios(sim.scene().bond_law);
  BondStiffness k;
  k.compute(sim.scene().bonds);
  if (std::getenv("PROBE_TIME")) {  // the cost of one estimate of the first state, per power-step setting
    for (int ps : {2, -1, 0, 1, 2, 4}) {
      Scene s = sim.scene();
      s.solver.time_step_power_steps = ps;
      TimeStepEstimate est;
      AssembledStiffness work;
      estimate_time_step(s, k, ratio, contacts_of(sim), est, work);  // as a run does: memory kept between estimates
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < 50; ++r) estimate_time_step(s, k, ratio, contacts_of(sim), est, work);
      std::printf("estimate with power steps %d: %.2f ms\n", ps,
                  std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 50);
    }
    return 0;
  }
  const double safety = sim.scene().solver.time_step_safety;
  std::size_t last_collapsed = 0;
  double next = 0.0, steps_split = 0.0, steps_even = 0.0, bound_even = even_split_bound(sim, ratio, k);
  std::printf("strain dt_used bound_split bound_even bound_slack collapsed in_tension contacts steps_split steps_even "
              "limited_by\n");
  for (;;) {
    const double strain = (top - sim.scene().walls[1].point.z()) / height;
    const double ramp = std::min(1.0, std::max(std::sqrt(strain / 0.005), 1e-3));
    sim.wall(1).velocity = Vec3(0, 0, -spec.punch_speed * ramp);
    const double dt = sim.time_step();
    sim.step();
    // What the previous kernel's step would have been at this state: re-evaluated at its own interval, and lowered
    // at once when bonds change state (as that kernel did).
    const std::size_t now_collapsed = sim.count_bonds(BondStatus::collapsed);
    if (sim.step_count() % sim.scene().solver.time_step_interval == 0) bound_even = even_split_bound(sim, ratio, k);
    else if (now_collapsed != last_collapsed) bound_even = std::min(bound_even, even_split_bound(sim, ratio, k));
    last_collapsed = now_collapsed;
    steps_split += 1.0;
    steps_even += dt / std::min(safety * bound_even, sim.time_step_estimate().rayleigh > 0
                                                         ? sim.scene().solver.rayleigh_fraction *
                                                               sim.time_step_estimate().rayleigh
                                                         : 1e300);
    if (strain < next) continue;
    next += every;
    const Scene& s = sim.scene();
    const Bonds& b = s.bonds;
    std::size_t collapsed = 0, tension = 0;
    Scene slack = s;
    for (std::size_t q = 0; q < b.size(); ++q) {
      if (b.status[q] != BondStatus::collapsed) continue;
      ++collapsed;
      const double len = (s.particles.position[b.second[q]] - s.particles.position[b.first[q]]).norm();
      if ((b.length0[q] - len) / b.length0[q] < b.max_compression[q]) ++tension;
      else slack.bonds.status[q] = BondStatus::intact;
    }
    const ContactState cs = contacts_of(sim);
    const double element = estimate_time_step(s, k, ratio, cs).element;
    std::printf("%.3f %.4g %.4g %.4g %.4g %zu %zu %zu %.0f %.0f %s\n", strain, sim.time_step(),
                sim.time_step_estimate().bound, even_split_bound(sim, ratio, k),
                estimate_time_step(slack, k, ratio, cs).bound, collapsed, tension,
                sim.active_contacts(), steps_split, steps_even, sim.time_step_estimate().limited_by.c_str());
    std::printf("  element %.4g rows:", 2 / std::sqrt(element));
    for (int ps : {0, 1, 2, 4, 8, 16})
      std::printf(" %d:%.4g", ps, 2 / std::sqrt(row_sum_bound(s, k, ratio, cs, ps).eigenvalue));
    std::printf(" power(300, lower bound on the exact) %.4g\n", 2 / std::sqrt(power_estimate(s, k, ratio, cs, 300)));
    std::fflush(stdout);
    if (strain >= spec.max_strain) break;
  }
}
