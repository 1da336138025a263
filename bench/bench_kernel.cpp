// Whole time steps of the DEM kernel on bonded random packings (generated specimens), in bond-steps per second.
//   bench_kernel --benchmark_filter=Step/particles:20000 --benchmark_min_time=3
// bench/compare_kernels.sh runs this file (and bench_scene.hpp) against an older kernel too, so both use only the
// Simulation API.
// Counters: bond_steps_per_s (bonds x steps / wall time), interaction_steps_per_s (bonds and touching contacts,
// counted at the start, x steps / wall time), particles, bonds, contacts (touching at the start), candidates
// (pairs the contact loop computes at the end: the contact list, or the Verlet list with an older kernel).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <memory>

#include "bench_scene.hpp"

using namespace aerobpm;

namespace {
void report(benchmark::State& state, const Simulation& sim, std::size_t contacts, std::uint64_t steps) {
  const double bonds = double(sim.bonds().size());
  state.counters["bond_steps_per_s"] = benchmark::Counter(bonds * double(steps), benchmark::Counter::kIsRate);
  state.counters["interaction_steps_per_s"] =
      benchmark::Counter((bonds + double(contacts)) * double(steps), benchmark::Counter::kIsRate);
  state.counters["particles"] = double(sim.particles().size());
  state.counters["bonds"] = bonds;
  state.counters["contacts"] = double(contacts);
  state.counters["candidates"] = double(sim.pairs().size());  // pairs computed each step, touching or not
}

void BM_Step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const double squeeze = 0.01 * double(state.range(2));
  omp_set_num_threads(threads);
  auto sim = std::make_unique<Simulation>(bench::squeezed_once(n, squeeze));
  const std::size_t contacts = sim->active_contacts();
  std::uint64_t steps = 0;
  for (auto _ : state) {
    sim->step();
    ++steps;
  }
  report(state, *sim, contacts, steps);
}
}  // namespace

// No MinTime here, so that --benchmark_min_time decides (the library's default is 0.5 s).
// A fresh state (squeezed by 2 %, few contacts) and a contact-rich one (20 %, about one contact per particle); the
// full-scale size (the 100k cases take a few minutes to squeeze).
BENCHMARK(BM_Step)
    ->Args({1000, 1, 2})
    ->Args({20000, 1, 2})
    ->Args({20000, 2, 2})
    ->Args({20000, 1, 20})  // one thread: for two binaries side by side, each on its own core
    ->Args({20000, 2, 20})
    ->Args({100000, 1, 2})  // full scale: the state no longer fits the caches
    ->Args({100000, 2, 2})
    ->ArgNames({"particles", "threads", "squeeze_percent"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
