// What a time step costs as the specimen grows, what each effect costs when on, and the memory per particle and
// per bond (docs/performance.md). Whole steps on the compression scene squeezed by 2 %, as in bench_kernel.
//   bench_effects --benchmark_filter=Size       throughput for 1k to 100k particles on 1 and 2 threads
//   bench_effects --benchmark_filter=Effect     20k particles, one thread, effects on and off, from one state
//                                               squeezed by 2 % and one by 20 % (where every particle has contacts)
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <omp.h>

#include <limits>
#include <map>
#include <memory>
#include <utility>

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

// The experiment's scene squeezed by `strain`, once per size and squeeze: every effects case then starts from
// this same state (squeezing by 20 % takes minutes) with its own effects, so the cases differ only in the
// effects and each costs one squeeze less.
const Scene& squeezed_experiment(std::size_t n, double strain) {
  static std::map<std::pair<std::size_t, double>, std::unique_ptr<Scene>> cache;
  auto& scene = cache[{n, strain}];
  if (!scene) {
    omp_set_num_threads(omp_get_num_procs());  // the squeeze on every core: its result does not depend on them
    scene = std::make_unique<Scene>(squeezed(n, ModelSpec::quasi_static_effects(), strain).sim->scene());
  }
  return *scene;
}

void time_steps(benchmark::State& state, const Built& b) {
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
}

void BM_Size(benchmark::State& state) {
  omp_set_num_threads(int(state.range(1)));
  const Built b = squeezed(std::size_t(state.range(0)), ModelSpec::quasi_static_effects());
  time_steps(state, b);
  const double np = double(b.sim->particles().size()), nb = double(b.sim->bonds().size());
  state.counters["B_per_particle"] = b.particle_bytes / np;
  state.counters["B_per_bond"] = b.bond_bytes / nb;
  state.counters["solver_B_per_particle"] = b.solver_bytes / np;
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
  Scene scene = squeezed_experiment(20000, 0.01 * double(state.range(1)));
  omp_set_num_threads(1);
  scene.effects = e;
  scene.break_strain = e.tensile_breakage ? 1e9 : std::numeric_limits<double>::infinity();  // checked, never met
  Built b;
  b.sim = std::make_unique<Simulation>(std::move(scene));
  time_steps(state, b);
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
