// Whole time steps of the DEM kernel on bonded random packings (generated specimens), in bond-steps per second.
//   bench_kernel --benchmark_filter=Step/particles:20000 --benchmark_min_time=3
// bench/compare_kernels.sh runs this file against an older kernel too, so it uses only the Simulation API.
// Counters: bond_steps_per_s (bonds x steps / wall time), particles, bonds, contacts (active at the end).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <memory>

#include "experiments/model.hpp"
#include "kernel/simulation.hpp"
#include "kernel/specimen/generator.hpp"
#include "kernel/specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
// Specimens of the compression cylinder coarse-grained to about n particles, generated once per size.
const Specimen& specimen(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Specimen>> cache;
  auto& s = cache[n];
  if (!s) {
    GeneratorSpec full = load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/full_scale.toml");
    s = std::make_unique<Specimen>(generate(coarse_grain(full, double(n))));
  }
  return *s;
}

// The compression scene squeezed by 2 % with every effect of the experiment on, so that contacts exist.
std::unique_ptr<Simulation> squeezed(std::size_t n, const Effects& effects) {
  ModelSpec m;
  m.effects = effects;
  Scene s = make_scene(specimen(n), m);
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    lo = std::min(lo, s.particles.position[i].z() - s.particles.radius[i]);
    hi = std::max(hi, s.particles.position[i].z() + s.particles.radius[i]);
  }
  s.walls.push_back(Wall::plane("platform", Vec3(0, 0, lo), Vec3::UnitZ()));
  s.walls.push_back(Wall::plane("punch", Vec3(0, 0, hi), -Vec3::UnitZ()));
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->wall(1).velocity = Vec3(0, 0, -5.0);
  while (sim->scene().walls[1].point.z() > hi - 0.02 * (hi - lo)) sim->step();
  sim->wall(1).velocity = Vec3(0, 0, -0.5);  // then on at the speed of the experiment
  return sim;
}

void report(benchmark::State& state, const Simulation& sim, std::uint64_t steps) {
  state.counters["bond_steps_per_s"] =
      benchmark::Counter(double(sim.bonds().size()) * double(steps), benchmark::Counter::kIsRate);
  state.counters["particles"] = double(sim.particles().size());
  state.counters["bonds"] = double(sim.bonds().size());
  state.counters["contacts"] = double(sim.active_contacts());
}

void BM_Step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  omp_set_num_threads(threads);
  // Squeezing takes far longer than the timed steps and Google Benchmark calls this function several times
  // (to pick the iteration count), so every call starts from a copy of one squeezed state. Results do not
  // depend on the thread count, so one state serves every count.
  static std::map<std::size_t, std::unique_ptr<Simulation>> cache;
  auto& start = cache[n];
  if (!start) start = squeezed(n, ModelSpec::quasi_static_effects());
  auto sim = std::make_unique<Simulation>(*start);
  std::uint64_t steps = 0;
  for (auto _ : state) {
    sim->step();
    ++steps;
  }
  report(state, *sim, steps);
}
}  // namespace

// No MinTime here, so that --benchmark_min_time decides (the library's default is 0.5 s).
BENCHMARK(BM_Step)
    ->Args({1000, 1})
    ->Args({20000, 1})
    ->Args({20000, 2})
    ->ArgNames({"particles", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
