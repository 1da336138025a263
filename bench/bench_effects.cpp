// What a time step costs as the specimen grows, what each effect costs when on, and the memory per particle and
// per bond (docs/performance.md). Whole steps on the compression scene squeezed by 2 %, as in bench_kernel.
//   bench_effects --benchmark_filter=Size       throughput for 1k to 100k particles on 1 and 2 threads
//   bench_effects --benchmark_filter=Effect     20k particles, one thread, effects on and off, squeezed by 2 %
//                                               and by 20 % (where every particle has contacts)
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <omp.h>

#include <memory>

#include "bench_scene.hpp"

using namespace aerobpm;

namespace {
std::size_t heap_in_use() { return mallinfo2().uordblks; }

struct Built {
  std::unique_ptr<Simulation> sim;
  double particle_bytes = 0, bond_bytes = 0, solver_bytes = 0;  // heap growth: state, and the solver's own
};

// The benchmark scene with these effects, and the heap its state and its solver take.
Built squeezed(std::size_t n, const Effects& effects, double strain = 0.02) {
  ModelSpec m;
  m.effects = effects;
  m.break_strain = 1e9;  // breakage checked on every bond, never triggered: the cost of the check alone
  Built b;
  double lo, hi;
  Scene s = bench::compression_scene(m, n, lo, hi);
  const std::size_t h0 = heap_in_use();
  Particles particles = s.particles;
  const std::size_t h1 = heap_in_use();
  Bonds bonds = s.bonds;
  const std::size_t h2 = heap_in_use();
  b.particle_bytes = double(h1 - h0), b.bond_bytes = double(h2 - h1);
  b.sim = std::make_unique<Simulation>(std::move(s));
  bench::squeeze(*b.sim, lo, hi, strain);
  b.solver_bytes = double(heap_in_use() - h2);
  return b;
}

void run(benchmark::State& state, std::size_t n, int threads, const Effects& effects, double strain = 0.02) {
  omp_set_num_threads(threads);
  Built b = squeezed(n, effects, strain);
  std::uint64_t steps = 0;
  for (auto _ : state) {
    b.sim->step();
    ++steps;
  }
  const double np = double(b.sim->particles().size()), nb = double(b.sim->bonds().size());
  state.counters["bond_steps_per_s"] = benchmark::Counter(nb * double(steps), benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] = benchmark::Counter(np * double(steps), benchmark::Counter::kIsRate);
  state.counters["particles"] = np;
  state.counters["bonds"] = nb;
  state.counters["contacts"] = double(b.sim->active_contacts());
  state.counters["B_per_particle"] = b.particle_bytes / np;
  state.counters["B_per_bond"] = b.bond_bytes / nb;
  state.counters["solver_B_per_particle"] = b.solver_bytes / np;
}

void BM_Size(benchmark::State& state) {
  run(state, std::size_t(state.range(0)), int(state.range(1)), ModelSpec::quasi_static_effects());
}

// range(0): 0 all effects of the experiment; 1 no rolling resistance; 2 no particle contacts (walls only);
// 3 with the tensile-breakage check; 4 no local damping; 5 bonds only (no contacts at all, no damping).
// range(1): the squeeze in percent.
void BM_Effect(benchmark::State& state) {
  Effects e = ModelSpec::quasi_static_effects();
  static const char* names[] = {"experiment", "no_rolling", "no_particle_contacts", "with_breakage",
                                "no_damping", "bonds_only"};
  switch (state.range(0)) {
    case 1: e.rolling_resistance = false; break;
    case 2: e.particle_contacts = false; break;
    case 3: e.tensile_breakage = true; break;
    case 4: e.damping = false; break;
    case 5: e.particle_contacts = e.wall_contacts = e.rolling_resistance = e.damping = false; break;
    default: break;
  }
  state.SetLabel(names[state.range(0)]);
  run(state, 20000, 1, e, 0.01 * double(state.range(1)));
}
}  // namespace

BENCHMARK(BM_Size)
    ->ArgsProduct({{1000, 2000, 5000, 10000, 20000, 50000, 100000}, {1, 2}})
    ->ArgNames({"particles", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();
BENCHMARK(BM_Effect)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 5, 1), {2, 20}})
    ->ArgNames({"effects", "squeeze_percent"})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

BENCHMARK_MAIN();
