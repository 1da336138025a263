#pragma once
// The benchmark scene shared by bench_kernel, bench_effects and bench_memory: the compression cylinder
// coarse-grained to about n particles, squeezed by 2 % so that contacts exist, then moving on at the speed of the
// experiment. Uses only the Simulation API, so that bench/compare_kernels.sh can build it against older kernels too.
#include <omp.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "experiments/model.hpp"
#include "kernel/simulation.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

namespace aerobpm::bench {

// Generated once per size.
inline const Specimen& specimen(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Specimen>> cache;
  auto& s = cache[n];
  if (!s) {
    GeneratorSpec full = load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/full_scale.toml");
    s = std::make_unique<Specimen>(generate(coarse_grain(full, double(n))));
  }
  return *s;
}

// The scene between a platform and a punch touching the specimen's lowest and highest spheres.
inline Scene compression_scene(const ModelSpec& m, std::size_t n, double& lo, double& hi) {
  Scene s = make_scene(specimen(n), m);
  lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    lo = std::min(lo, s.particles.position[i].z() - s.particles.radius[i]);
    hi = std::max(hi, s.particles.position[i].z() + s.particles.radius[i]);
  }
  s.walls.push_back(Wall::plane("platform", Vec3(0, 0, lo), Vec3::UnitZ()));
  s.walls.push_back(Wall::plane("punch", Vec3(0, 0, hi), -Vec3::UnitZ()));
  return s;
}

// Squeezes a simulation of that scene by `strain` (2 %: few contacts yet), then sets the punch to the
// experiment's 0.5 m/s.
inline void squeeze(Simulation& sim, double lo, double hi, double strain = 0.02) {
  sim.wall(1).velocity = Vec3(0, 0, -5.0);
  while (sim.scene().walls[1].point.z() > hi - strain * (hi - lo)) sim.step();
  sim.wall(1).velocity = Vec3(0, 0, -0.5);
}

inline std::unique_ptr<Simulation> squeezed(std::size_t n, const ModelSpec& m, double strain = 0.02) {
  double lo, hi;
  auto sim = std::make_unique<Simulation>(compression_scene(m, n, lo, hi));
  squeeze(*sim, lo, hi, strain);
  return sim;
}

// The quasi-static scene of n particles squeezed by `strain`, computed once per (n, strain) on every core (the
// state does not depend on the thread count): squeezing takes far longer than the timed steps, and Google Benchmark
// calls a benchmark several times to pick its iteration count, so each call copies this state.
inline const Simulation& squeezed_once(std::size_t n, double strain) {
  static std::map<std::pair<std::size_t, double>, std::unique_ptr<Simulation>> cache;
  auto& start = cache[{n, strain}];
  if (!start) {
    ModelSpec m;
    m.effects = ModelSpec::quasi_static_effects();
    const int threads = omp_get_max_threads();
    omp_set_num_threads(omp_get_num_procs());
    start = squeezed(n, m, strain);
    omp_set_num_threads(threads);
  }
  return *start;
}

}  // namespace aerobpm::bench
