// The load/unload compression experiment on a small specimen (~500 particles).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "calibrate/cost.hpp"
#include "calibrate/modulus.hpp"
#include "experiments/compression.hpp"
#include "kernel/simulation.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
const Specimen& small_specimen(std::uint64_t seed = 1) {
  static std::map<std::uint64_t, Specimen> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) {
    GeneratorSpec spec = load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_500.toml");
    spec.seed = seed;
    it = cache.emplace(seed, generate(spec)).first;
  }
  return it->second;
}

ModelSpec paper_model() {
  ModelSpec m;
  m.bond_youngs = 20e6;
  m.bond_law = AerogelLaw{0.0352, -0.3, 30.0};
  return m;
}

// Tangent modulus of the loading branch between two strains (least squares).
double tangent(const Curve& c, double from, double to) { return youngs_modulus(c, {from, to}); }
}  // namespace

TEST_CASE("compression with the paper's law: elastic to ~4 %, yielding beyond, elastic recovery", "[compression]") {
  CompressionSpec spec;
  spec.punch_speed = 2.0;
  const CompressionRun run = run_compression(small_specimen(), paper_model(), spec);
  const Curve& c = run.curve;
  const double e_initial = tangent(c, 0.004, 0.02), e_upper = tangent(c, 0.02, 0.035);
  const double e_yield = tangent(c, 0.06, 0.12);
  INFO("tangent moduli: " << e_initial * 1e-6 << " MPa (0.4-2 %), " << e_upper * 1e-6 << " MPa (2-3.5 %), "
                          << e_yield * 1e-6 << " MPa (6-12 %); residual strain " << run.summary.residual_strain);
  CHECK(std::abs(e_upper / e_initial - 1.0) < 0.15);  // linear up to about 4 %
  CHECK(e_yield < 0.5 * e_initial);                    // then yielding
  CHECK(run.summary.bonds_collapsed > 0);
  CHECK(c.load.strain.back() == Approx(0.4).margin(0.002));
  // Unloading recovers part of the strain elastically: the force vanishes well before the punch is back.
  CHECK(run.summary.residual_strain < 0.4 - 0.01);
  CHECK(run.summary.residual_strain > 0.0);
  CHECK(c.unload.stress.front() > 0.0);
}

TEST_CASE("elastic bonds and 2 % strain: unloading retraces loading within 2 %", "[compression]") {
  ModelSpec m = paper_model();
  m.bond_law = LinearElasticLaw{};
  CompressionSpec spec;
  spec.max_strain = 0.02;
  spec.punch_speed = 0.1;  // the elastic range rings at 0.5 m/s (3-8 % gaps); it is quasi-static at 0.1 m/s
  spec.slow_strain = 0.0;   // already slow throughout
  const CompressionRun run = run_compression(small_specimen(), m, spec);
  const double peak = *std::max_element(run.curve.load.stress.begin(), run.curve.load.stress.end());
  double worst = 0.0;
  for (double e = 0.002; e <= 0.018 + 1e-12; e += 0.002)
    worst = std::max(worst, std::abs(branch_value(run.curve.unload, e, true) - branch_value(run.curve.load, e, false)));
  INFO("largest loading/unloading gap " << worst / peak * 100 << " % of the peak stress " << peak * 1e-6 << " MPa");
  CHECK(worst <= 0.02 * peak);
  CHECK(run.summary.bonds_collapsed == 0);
}

TEST_CASE("scaling bond and particle moduli by lambda scales the quasi-static curve by lambda", "[compression]") {
  CompressionSpec spec;
  spec.max_strain = 0.12;
  spec.punch_speed = 0.25;  // distance 0.96 % at 0.5 m/s, 0.78 % at 0.25 m/s: slow enough to be quasi-static
  spec.slow_strain = 0.0;
  const double lambda = 3.0;
  const ModelSpec base = paper_model();
  const Curve c1 = run_compression(small_specimen(), base, spec).curve;
  Curve c3 = run_compression(small_specimen(), base.scaled(lambda), spec).curve;
  for (auto* b : {&c3.load, &c3.unload})
    for (auto& s : b->stress) s /= lambda;
  const double distance = curve_distance(c1, c3).total(), area = curve_area(c1);
  INFO("Eq. 3 distance between the base curve and the scaled curve / lambda: " << distance / area * 100 << " % of the area");
  CHECK(distance <= 0.01 * area);
}

TEST_CASE("the same run twice gives identical curves, and specimens run in parallel change nothing", "[compression]") {
  CompressionSpec spec;
  spec.max_strain = 0.08;
  spec.punch_speed = 4.0;
  const std::vector<Specimen> two = {small_specimen(1), small_specimen(2)};
  const CompressionRun a = run_compression(two[0], paper_model(), spec);
  const CompressionRun b = run_compression(two[0], paper_model(), spec);
  CHECK(a.curve.load.stress == b.curve.load.stress);
  CHECK(a.curve.unload.stress == b.curve.unload.stress);
  const EnsembleRun e = run_compression_ensemble(two, paper_model(), spec);
  CHECK(e.runs[0].curve.load.stress == a.curve.load.stress);
  const CompressionRun second = run_compression(two[1], paper_model(), spec);
  CHECK(e.runs[1].curve.unload.stress == second.curve.unload.stress);
  // The mean is the average of the two at every point.
  CHECK(e.mean.load.stress[10] == Approx(0.5 * (a.curve.load.stress[10] + second.curve.load.stress[10])));
}

TEST_CASE("the run summary names the strain it turned at and where the energy ratio was tracked from",
          "[compression]") {
  CompressionSpec spec;
  spec.punch_speed = 2.0;
  spec.max_strain = 0.01;
  spec.slow_strain = 0.0;
  const RunSummary s = run_compression(small_specimen(), paper_model(), spec).summary;
  // The turn is the first step past max_strain: within one step's travel of it.
  CHECK(s.turn_strain >= 0.01);
  CHECK(s.turn_strain < 0.0101);
  // A 1 % test tracks the ratio from half its strain (not from 1 %, which it never passes).
  CHECK(s.kinetic_ratio_from == 0.005);
  CHECK(s.max_kinetic_ratio > 0.0);
  CHECK(s.max_kinetic_ratio >= s.final_kinetic_ratio);
}

TEST_CASE("a punch too fast for the strain grid: steps per interval as 1 / speed, the fastest admissible speed named",
          "[compression]") {
  CompressionSpec spec;
  spec.punch_speed = 1.0;
  const double steps = steps_per_grid_interval(small_specimen(), paper_model(), spec);
  CHECK(steps > kQuasiStaticStepsPerGridInterval);
  spec.punch_speed = 4.0;
  CHECK(steps_per_grid_interval(small_specimen(), paper_model(), spec) == Approx(steps / 4.0).epsilon(1e-12));
  // Half a step per interval at 2 m/s: 1 m/s would give the one step every point needs.
  spec.punch_speed = 2.0;
  const std::string refused = punch_speed_problem(0.5, spec);
  INFO(refused);
  CHECK(refused.find("no sample at all") != std::string::npos);
  CHECK(refused.find("at most 1000 mm/s") != std::string::npos);
  // Five steps: sampled coarsely; 10 would take 1 m/s.
  const std::string coarse = punch_speed_problem(5.0, spec);
  INFO(coarse);
  CHECK(coarse.find("far from quasi-static") != std::string::npos);
  CHECK(coarse.find("at most 1000 mm/s") != std::string::npos);
}

// A run that goes unstable is run again at half the safety (what the calibration asks for, so that one corner of
// its box does not end a fit); the retried run is exactly the run configured at the safety it ended with.
TEST_CASE("an unstable run is retried at half the time step safety, and is then the run at that safety",
          "[compression]") {
  CompressionSpec spec;
  spec.punch_speed = 2.0;
  spec.max_strain = 0.05;
  ModelSpec m = paper_model();
  m.solver.time_step_safety = 3.2;  // four times the default: unstable within a few steps
  CHECK_THROWS_AS(run_compression(small_specimen(), m, spec), SimulationError);
  spec.unstable_retries = 1;  // 3.2, then 1.6 (the 1,000-particle run blew up at 1.6)
  const auto at = [&](double safety) {
    ModelSpec direct = m;
    direct.solver.time_step_safety = safety;
    CompressionSpec once = spec;
    once.unstable_retries = 0;
    return run_compression(small_specimen(), direct, once);
  };
  std::optional<CompressionRun> at_1p6;
  try {
    at_1p6 = at(1.6);
  } catch (const SimulationError&) {
  }
  if (!at_1p6) CHECK_THROWS_AS(run_compression(small_specimen(), m, spec), SimulationError);
  spec.unstable_retries = 2;
  const CompressionRun retried = run_compression(small_specimen(), m, spec);
  const CompressionRun expected = at_1p6 ? *at_1p6 : at(0.8);
  CHECK(retried.summary.steps == expected.summary.steps);
  CHECK(retried.curve.load.stress == expected.curve.load.stress);
  CHECK(retried.curve.unload.stress == expected.curve.unload.stress);
}
