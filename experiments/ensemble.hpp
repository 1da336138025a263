#pragma once
// Running one experiment on K specimens and averaging their curves, shared by compression and bending.
// Specimens run side by side (one thread each, their own loops serial: no nested parallelism) when there are
// several and the largest is below kParallelSpecimensBelow; otherwise one after the other with threads inside
// each run. Either way every run is bitwise the same as on its own.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "experiments/curve.hpp"
#include "kernel/specimen/specimen.hpp"

namespace aerobpm {

// The specimen count above which threads go inside each run instead of across runs.
inline constexpr std::size_t kParallelSpecimensBelow = 60000;

template <class Run>
struct Ensemble {
  Curve mean;  // mean and standard deviation over the specimens
  std::vector<Run> runs;
  bool parallel_specimens = false;
  double wall_seconds = 0.0;
};

// run_one(specimen, k) -> Run, where Run has a `curve`.
template <class Run, class RunOne>
Ensemble<Run> run_ensemble(const std::vector<Specimen>& specimens, RunOne&& run_one) {
  const auto t0 = std::chrono::steady_clock::now();
  Ensemble<Run> out;
  out.runs.resize(specimens.size());
  std::size_t largest = 0;
  for (const auto& s : specimens) largest = std::max(largest, s.particles.size());
  out.parallel_specimens = specimens.size() > 1 && omp_get_max_threads() > 1 && largest < kParallelSpecimensBelow;
  if (out.parallel_specimens) {
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t k = 0; k < specimens.size(); ++k) out.runs[k] = run_one(specimens[k], k);
  } else {
    // Not inside an `omp parallel ... if (false)`: the runs' own loops would then be nested regions, which
    // libgomp runs on one thread (and creates threads for) unless nesting is enabled.
    for (std::size_t k = 0; k < specimens.size(); ++k) out.runs[k] = run_one(specimens[k], k);
  }
  std::vector<Curve> curves;
  for (const auto& r : out.runs) curves.push_back(r.curve);
  out.mean = average_curves(curves);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace aerobpm
