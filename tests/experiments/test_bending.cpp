// Three-point bending on a small horizontal specimen (~2,000 particles).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "calibrate/cost.hpp"
#include "experiments/bending.hpp"
#include "experiments/bending_config.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
Specimen load_beam(const std::string& preset) {
  return generate(load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/" + preset));
}
const Specimen& beam() {
  static const Specimen s = load_beam("bending_cg_2k.toml");
  return s;
}

ModelSpec model() {
  ModelSpec m;
  m.bond_youngs = 14e6;
  m.particle_youngs_ratio = 0.3;
  m.bond_law = AerogelLaw{0.0352, -0.3, 30.0};
  return m;
}

BendingSpec slow_bend() {
  BendingSpec b;
  b.max_displacement = 1.5e-3;
  b.punch_speed = 0.1;  // the first bending mode of this beam has a period of ~1.2 ms: 0.1 m/s is quasi-static
  b.spacing = 0.05e-3;
  return b;
}

// L1 distance of two force-displacement loading branches, relative to the area under the first.
double relative_distance(const CurveBranch& a, const CurveBranch& b) {
  double d = 0.0, area = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    d += std::abs(a.stress[k] - b.stress[k]), area += std::abs(a.stress[k]);
  return d / area;
}
}  // namespace

TEST_CASE("bending: the supports carry the punch force, half each", "[bending]") {
  // 5,000 particles: the punch's resultant wanders by about a particle radius, which on 2,000 particles
  // (r = 0.57 mm) already shifts 5 % of the load from one support to the other.
  // Without Cundall's local damping: it pushes every moving particle against its velocity, an external force
  // that takes ~2 % of the load off the supports while the beam deflects (docs/bending.md).
  ModelSpec m = model();
  m.effects.damping = false;
  const BendingRun r = run_bending(load_beam("bending_cg_5k.toml"), m, slow_bend());
  REQUIRE(r.peak_force > 0.0);
  // Over the second half of the travel (well loaded): the mean forces, because the beam still rings faintly in
  // its first bending mode, which moves load between punch and supports from one grid point to the next.
  double f = 0.0, a = 0.0, b = 0.0;
  const std::size_t n = std::min({r.curve.load.size(), r.support_a.size(), r.support_b.size()});
  for (std::size_t k = n / 2; k < n; ++k)
    f += r.curve.load.stress[k], a += r.support_a.stress[k], b += r.support_b.stress[k];
  const double worst_sum = std::abs(a + b - f) / f;
  const double worst_half = std::max(std::abs(a / f - 0.5), std::abs(b / f - 0.5)) / 0.5;
  std::printf("peak force %.4g N; supports - punch: %.3f %%; largest deviation of a support from half, relative to "
              "half: %.3f %%\n", r.peak_force, 100 * worst_sum, 100 * worst_half);
  INFO("peak force " << r.peak_force << " N; supports - punch: " << 100 * worst_sum
                     << " %; largest deviation of a support from half, relative to half: " << 100 * worst_half << " %");
  CHECK(worst_sum <= 0.02);
  CHECK(worst_half <= 0.05);
}

TEST_CASE("bending: scaling the moduli by lambda scales the quasi-static force curve by lambda", "[bending]") {
  const double lambda = 3.0;
  const BendingRun a = run_bending(beam(), model(), slow_bend());
  BendingRun b = run_bending(beam(), model().scaled(lambda), slow_bend());
  for (auto& f : b.curve.load.stress) f /= lambda;
  const double d = relative_distance(a.curve.load, b.curve.load);
  INFO("distance between the force curve and the scaled one / lambda: " << 100 * d << " % of its area");
  CHECK(d <= 0.01);
}

TEST_CASE("bending: the same run twice gives identical curves", "[bending]") {
  BendingSpec spec = slow_bend();
  spec.max_displacement = 0.5e-3;
  spec.punch_speed = 1.0;
  const BendingRun a = run_bending(beam(), model(), spec), b = run_bending(beam(), model(), spec);
  CHECK(a.curve.load.stress == b.curve.load.stress);
  CHECK(a.support_a.stress == b.support_a.stress);
}

TEST_CASE("bending with tensile breakage records broken bonds", "[bending]") {
  ModelSpec m = model();
  m.effects.tensile_breakage = true;
  m.break_strain = 0.003;  // the largest tensile bond strain reaches 0.5-1 % at 1.5 mm
  BendingSpec spec = slow_bend();
  spec.punch_speed = 0.5;
  const BendingRun r = run_bending(beam(), m, spec);
  CHECK(r.summary.bonds_broken > 0);
  CHECK(r.broken.stress.back() == Approx(double(r.summary.bonds_broken)).epsilon(0.05));
  CHECK(std::is_sorted(r.broken.stress.begin(), r.broken.stress.end()));  // bonds do not heal
}

TEST_CASE("bending: the test's length is estimated before it starts, and a crawling punch is refused", "[bending]") {
  // Shorter than the ramp would test its square root; 0.2 mm and back takes the ramp in full, twice.
  BendingSpec spec;
  spec.max_displacement = 0.2e-3;
  spec.punch_speed = 1.0;
  spec.spacing = 0.02e-3;
  spec.unload = true;
  const double estimate = estimated_steps(beam(), model(), spec);
  const BendingRun r = run_bending(beam(), model(), spec);
  const double ratio = double(r.summary.steps) / estimate;
  std::printf("bending length: estimated %.0f time steps, ran %llu\n", estimate,
              static_cast<unsigned long long>(r.summary.steps));
  INFO("estimated " << estimate << " time steps, ran " << r.summary.steps);
  CHECK(ratio >= 1.0 / 1.5);
  CHECK(ratio <= 1.5);

  // The declared slowest punch: about 1e12 steps on this beam.
  const std::vector<Specimen> specimens{beam()};
  const ConfigTable crawl = ConfigTable::parse("[bending]\npunch_speed_mm_s = 1e-6\n", "crawl.toml");
  CHECK_THROWS_WITH(check_punch_speed(crawl, specimens, model(), read_bending_spec(crawl)),
                    Catch::Contains("crawl.toml: [bending] punch_speed_mm_s (line 2): at 1e-06 mm/s the test would "
                                    "take about") &&
                        Catch::Contains("more than [bending] max_steps = 1e+09; give a faster punch, or raise "
                                        "max_steps to run it anyway"));
  const ConfigTable allowed =
      ConfigTable::parse("[bending]\npunch_speed_mm_s = 1e-6\nmax_steps = 1e15\n", "allowed.toml");
  CHECK_NOTHROW(check_punch_speed(allowed, specimens, model(), read_bending_spec(allowed)));
}
