// How run_ensemble spreads the threads: across specimens, or inside each run.
#include <catch2/catch.hpp>
#include <omp.h>

#include <tuple>
#include <vector>

#include "experiments/ensemble.hpp"

using namespace aerobpm;

namespace {
struct Probe {
  Curve curve;
  int level = -1;  // nesting level of parallel regions around the run
  int team = 0;    // threads a parallel region inside the run gets
};
auto wire_fields(Probe& p) { return std::tie(p.curve, p.level, p.team); }

Probe probe(const Specimen&, std::size_t) {
  Probe r;
  r.curve.load.strain = {0.0}, r.curve.load.stress = {0.0}, r.curve.load.stress_std = {0.0};
  r.level = omp_get_level();
#pragma omp parallel
  {
#pragma omp single
    r.team = omp_get_num_threads();
  }
  return r;
}

std::vector<Specimen> specimens(std::size_t k, std::size_t particles) {
  std::vector<Specimen> s(k);
  for (auto& x : s) x.particles.radius.assign(particles, 1e-4);
  return s;
}
}  // namespace

TEST_CASE("one specimen: the run is not inside a parallel region and its loops get every thread", "[ensemble]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  const auto e = run_ensemble<Probe>(specimens(1, 100), probe);
  omp_set_num_threads(before);
  CHECK_FALSE(e.parallel_specimens);
  CHECK(e.runs[0].level == 0);  // inside an `omp parallel if (false)` it was 1, and the loops ran on one thread
  CHECK(e.runs[0].team == 2);
}

TEST_CASE("large specimens run one after the other with threads inside; small ones side by side", "[ensemble]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);
  const auto large = run_ensemble<Probe>(specimens(2, kParallelSpecimensBelow), probe);
  const auto small = run_ensemble<Probe>(specimens(3, 100), probe);
  omp_set_num_threads(before);
  CHECK_FALSE(large.parallel_specimens);
  for (const auto& r : large.runs) CHECK((r.level == 0 && r.team == 2));
  CHECK(small.parallel_specimens);
  for (const auto& r : small.runs) CHECK((r.level == 1 && r.team == 1));  // no nested threads
}
