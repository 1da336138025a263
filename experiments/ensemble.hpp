#pragma once
// Running one experiment on K specimens and averaging their curves, shared by compression and bending.
// The specimens are spread over the ranks (specimen k on rank k mod R, kernel/ranks.hpp); a rank's specimens run
// side by side (one thread each, their own loops serial: no nested parallelism) when it has several and the
// largest is below kParallelSpecimensBelow; otherwise one after the other with threads inside each run. Either
// way every run is bitwise the same as on its own, and the mean is taken over the runs in specimen order.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "experiments/curve.hpp"
#include "kernel/ranks.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The specimen count above which threads go inside each run instead of across runs.
inline constexpr std::size_t kParallelSpecimensBelow = 60000;

template <class Run>
struct Ensemble {
  Curve mean;  // mean and standard deviation over the specimens
  std::vector<Run> runs;
  bool parallel_specimens = false;  // this rank ran its specimens side by side
  double wall_seconds = 0.0;
};

// Whether `count` runs on these specimens go side by side on one thread each rather than one after the other
// with every thread inside each run. Not inside an `omp parallel ... if (false)` when they do not: the runs' own
// loops would then be nested regions, which libgomp runs on one thread unless nesting is enabled.
inline bool runs_side_by_side(std::size_t count, const std::vector<Specimen>& specimens) {
  std::size_t largest = 0;
  for (const auto& s : specimens) largest = std::max(largest, s.particles.size());
  return count > 1 && omp_get_max_threads() > 1 && largest < kParallelSpecimensBelow;
}

// Specimen k as an item in an error message.
inline std::string specimen_item(const std::vector<Specimen>& specimens, std::size_t k) {
  return fmt::format("specimen {} of {} (seed {})", k + 1, specimens.size(), specimens[k].spec.seed);
}

// The ensembles of `models` variants of an experiment on the same specimens, all at once: each (variant m,
// specimen k) is an item (i = m K + k) spread over the ranks. run_one(specimen, k, m, task) -> Run, where Run has
// a `curve` and wire_fields (kernel/wire.hpp) and task numbers this rank's items from 0 (for Progress).
// variant(m) names variant m in an error message ("" when there is one).
template <class Run, class RunOne>
std::vector<Ensemble<Run>> run_ensembles(const std::vector<Specimen>& specimens, std::size_t models, RunOne&& run_one,
                                         const std::function<std::string(std::size_t)>& variant,
                                         const Ranks& ranks = Ranks::single()) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t k_count = specimens.size(), n = models * k_count;
  const bool side_by_side = runs_side_by_side(ranks.own_items(n).size(), specimens);
  const std::size_t r_count = std::size_t(ranks.size());
  std::vector<Run> runs = ranks.map<Run>(
      n, [&](std::size_t i) { return run_one(specimens[i % k_count], i % k_count, i / k_count, i / r_count); },
      [&](std::size_t i) {
        const std::string v = variant(i / k_count);
        return v.empty() ? specimen_item(specimens, i % k_count) : v + ", " + specimen_item(specimens, i % k_count);
      },
      side_by_side);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<Ensemble<Run>> out(models);
  for (std::size_t m = 0; m < models; ++m) {
    Ensemble<Run>& e = out[m];
    std::vector<Curve> curves;
    for (std::size_t k = 0; k < k_count; ++k) {
      e.runs.push_back(std::move(runs[m * k_count + k]));
      curves.push_back(e.runs.back().curve);
    }
    e.mean = average_curves(curves);  // over the specimens in their order, whichever rank ran them
    e.parallel_specimens = side_by_side;
    e.wall_seconds = wall;
  }
  return out;
}

// One ensemble: run_one(specimen, task) -> Run, task as above (the specimen's index on one rank).
template <class Run, class RunOne>
Ensemble<Run> run_ensemble(const std::vector<Specimen>& specimens, RunOne&& run_one,
                           const Ranks& ranks = Ranks::single()) {
  auto one = [&](const Specimen& s, std::size_t, std::size_t, std::size_t task) { return run_one(s, task); };
  return std::move(run_ensembles<Run>(specimens, 1, one, [](std::size_t) { return std::string(); }, ranks).front());
}

}  // namespace aerobpm
