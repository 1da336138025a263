// The machine's streaming bandwidth and the share of it a time step achieves.
//   bench_memory --benchmark_min_time=2
// BM_Triad: a[i] = b[i] + s c[i] over three arrays of 256 MiB each (STREAM's triad; 24 bytes an element counted,
// as STREAM counts them: the write-allocate read of `a` is not). BM_StepTraffic: whole time steps of the scene of
// bench_kernel, with the bytes a step must move at least (every array its loops read or write, each element once:
// step_bytes() below) over the wall time. Their ratio at the same thread count is the fraction of the bandwidth
// the step achieves; the caches can hold part of a state from step to step, so at 20k it can exceed what the
// memory alone would give.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <memory>
#include <vector>

#include "bench_scene.hpp"

using namespace aerobpm;

namespace {

void BM_Triad(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  constexpr std::size_t n = std::size_t(1) << 25;  // 256 MiB of doubles an array
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  omp_set_num_threads(threads);
  const double s = 3.0;
  // First touch by the threads that stream them, so that each thread's part is in its own pages.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
  for (auto _ : state) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(3 * sizeof(double) * n));
}

// The bytes a step reads and writes at least: every element of every array its loops touch, once (kernel/
// simulation.cpp's kick_and_drift, compute_forces, gather; kernel/bond_forces.hpp, contact_forces.hpp). A
// particle's position, velocity and angular velocity are read by the bond and the contact loop, each counted
// once per loop; a slot written by the force loops and read by the gather counts twice.
struct StepBytes {
  double per_particle, per_bond, per_pair, per_wall_pair;
};
StepBytes step_bytes(const Simulation& sim) {
  const Effects& fx = sim.scene().effects;
  const bool pairs = fx.particle_contacts, walls = fx.wall_contacts && !sim.scene().walls.empty();
  const bool contact_list = pairs && &sim.verlet_pairs() != &sim.pairs();
  constexpr double v3 = 24, d = 8, u32 = 4;
  // kick_and_drift: prescribed flag, mass, inertia, radius, force, moment read; velocity, angular velocity,
  // position read and written; the lists' reference positions read.
  double particle = 1 + 3 * d + 2 * v3 + 2 * 3 * v3 + v3 * (double(pairs) + double(contact_list) + double(walls));
  particle += 3 * v3;                             // the bond loop's ends: position, velocity, angular velocity
  if (pairs) particle += 3 * v3 + d;              // the contact loop's ends, with the radius
  particle += u32 * (1 + 2 * double(pairs) + double(walls));  // the gather's start offsets
  particle += 1 + 2 * d + 2 * 2 * v3 + 2 * v3;    // gather: flag, mass, inertia; velocities read and written; sums
  // A bond: its ends, length0, modulus, status and c_max (read, written), the shear force, bending and torsion
  // moments (read, written), five stiffness columns; three slots written and read, its two incidence entries.
  const double bond = 2 * u32 + 2 * d + 2 * (1 + d) + 2 * (2 * v3 + d) + 5 * d + 2 * 3 * v3 + 2 * u32;
  // A pair computed: its ends, five constants, its spring (read, written); force, two moments and stiffness
  // written and read by the gather (the stiffness by the time-step bound, not every step: once), by_second.
  const double pair = 2 * u32 + 5 * d + 2 * v3 + 2 * 3 * v3 + d + u32;
  // A wall pair: particle and wall, spring (read, written), force, moment, stiffness written, force and moment read.
  const double wall_pair = 2 * u32 + 2 * v3 + 2 * v3 + d + 2 * v3;
  return {particle, bond, pairs ? pair : 0.0, walls ? wall_pair : 0.0};
}

void BM_StepTraffic(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const double squeeze = 0.01 * double(state.range(2));
  omp_set_num_threads(threads);
  auto sim = std::make_unique<Simulation>(bench::squeezed_once(n, squeeze));
  std::uint64_t steps = 0;
  for (auto _ : state) {
    sim->step();
    ++steps;
  }
  const StepBytes b = step_bytes(*sim);
  const double bytes = b.per_particle * double(sim->particles().size()) + b.per_bond * double(sim->bonds().size()) +
                       b.per_pair * double(sim->pairs().size()) + b.per_wall_pair * double(sim->wall_pairs().size());
  state.counters["bytes_per_step"] = bytes;
  state.counters["bytes_per_s"] = benchmark::Counter(bytes * double(steps), benchmark::Counter::kIsRate);
  state.counters["particles"] = double(sim->particles().size());
  state.counters["bonds"] = double(sim->bonds().size());
  state.counters["pairs"] = double(sim->pairs().size());
  state.counters["B_per_particle"] = b.per_particle;
  state.counters["B_per_bond"] = b.per_bond;
  state.counters["B_per_pair"] = b.per_pair;
}

}  // namespace

BENCHMARK(BM_Triad)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
// Fresh (2 % squeezed) and contact-rich (20 %) at 20k; fresh and contact-rich at the full scale's 100k.
BENCHMARK(BM_StepTraffic)
    ->Args({20000, 1, 2})
    ->Args({20000, 2, 2})
    ->Args({20000, 1, 20})
    ->Args({20000, 2, 20})
    ->Args({100000, 1, 2})
    ->Args({100000, 2, 2})
    ->Args({100000, 1, 20})
    ->Args({100000, 2, 20})
    ->ArgNames({"particles", "threads", "squeeze_percent"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
