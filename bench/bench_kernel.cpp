// Whole time steps of the DEM kernel on bonded random packings (generated specimens), in bond-steps per second.
//   bench_kernel --benchmark_filter=Step/particles:20000 --benchmark_min_time=3
// bench/compare_kernels.sh runs this file (and bench_scene.hpp) against an older kernel too, so both use only the
// Simulation API.
// Counters: bond_steps_per_s (bonds x steps / wall time), particles, bonds, contacts (active at the end).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <map>
#include <memory>

#include "bench_scene.hpp"

using namespace aerobpm;

namespace {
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
  if (!start) {
    ModelSpec m;
    m.effects = ModelSpec::quasi_static_effects();
    start = bench::squeezed(n, m);
  }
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
