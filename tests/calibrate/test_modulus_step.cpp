// Step 1 of the calibration: the measured curve's linear window, and E_b without the bias of bonds that yield
// inside it: either E_b tied to each law of step 2 (its own modulus in the window), or, the paper's route, the
// fitted law's own modulus checked after step 2 and E_b rescaled until the two agree.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "calibrate/calibration.hpp"
#include "calibrate/modulus.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
// Linear with slope 6 MPa (and an offset) up to `knee`, then a slope falling linearly with strain at `rate`.
Curve bent_curve(double knee, double rate) {
  Curve c;
  for (int k = 0; k <= 100; ++k) {
    const double e = 0.002 * k, d = std::max(e - knee, 0.0);
    c.load.push(e, 1e5 + 6e6 * e - 0.5 * rate * d * d);
  }
  return c;
}
}  // namespace

TEST_CASE("linear window: a straight curve keeps the whole window", "[modulus]") {
  const LinearWindow w = linear_window(bent_curve(1.0, 0.0), {0.01, 0.04}, 0.01);
  CHECK(w.linear);
  CHECK(w.window.from == 0.01);
  CHECK(w.window.to == Approx(0.04).margin(1e-12));
  CHECK(w.points == 16);
}

TEST_CASE("linear window: it ends where the slope starts to fall, and the slope there is the elastic one",
          "[modulus]") {
  // Bending from 2 %: the slope falls by 1.5 MPa (a quarter of 6 MPa) per 1 % strain. The line through the first
  // five points (1-1.8 %) is the elastic one; the curve is 1 % below it at 2.6 % strain.
  const Curve c = bent_curve(0.02, 1.5e8);
  const LinearWindow w = linear_window(c, {0.01, 0.04}, 0.01);
  CHECK_FALSE(w.linear);
  CHECK(w.window.to == Approx(0.024).margin(1e-12));
  // The paper's fixed window is biased by far more than the tolerance, the linear one by less.
  const double fixed = youngs_modulus(c, {0.01, 0.04}), found = youngs_modulus(c, w.window);
  CHECK(fixed / 6e6 - 1.0 < -0.1);
  CHECK(std::abs(found / 6e6 - 1.0) <= 0.01);
}

TEST_CASE("linear window: a curve bent from its start gets the fewest points, flagged not linear", "[modulus]") {
  const LinearWindow w = linear_window(bent_curve(0.0, 1.5e9), {0.01, 0.04}, 0.01, 5);
  CHECK_FALSE(w.linear);
  CHECK(w.points == 5);
  CHECK(w.window.to == Approx(0.018).margin(1e-12));
  CHECK_THROWS_WITH(linear_window(bent_curve(0.0, 0.0), {0.5, 0.6}, 0.01), Catch::Contains("only 0 loading points"));
}

namespace {
// A synthetic curve made with E_b = 20 MPa and a law that yields at `yield` (the 300-particle specimen yields
// abruptly: the curve is linear to about the yield strain, then drops); the calibration starts at 30 MPa with the
// true law and fits alpha only, with a budget of three evaluations a round: step 1 and then either the tie of E_b
// to each law (per_law) or the check and the rescaling carry E_b.
// The runs load to 5 % at 0.5 m/s, slow enough for this specimen's elastic range not to ring.
CalibrationResult step1_from_synthetic(const Specimen& specimen, double yield, double linearity_tolerance,
                                       bool per_law = false) {
  CalibrationProblem p;
  p.specimens = {specimen};
  p.model.bond_youngs = 20e6;
  p.model.bond_law = AerogelLaw{yield, -0.3, 30.0};
  p.compression.punch_speed = 0.5;
  p.compression.slow_strain = 0.0;
  p.compression.max_strain = 0.05;
  p.compression.unload = false;
  p.measured.path = "synthetic";
  p.measured.curve = run_compression(specimen, p.model, p.compression).curve;
  p.model.bond_youngs = 30e6;

  CalibrationSpec spec;
  spec.linearity_tolerance = linearity_tolerance;
  spec.modulus_speed_ratio = 1.0;  // the synthetic curve is made at the full runs' speed
  spec.modulus_per_law = per_law;
  spec.fit = {2};
  spec.lower = {1.0}, spec.upper = {300.0};
  spec.max_evaluations = 3;
  spec.max_consistency_rounds = 3;
  spec.global_points = 0, spec.starts = 1, spec.noise_samples = 0, spec.assess_uncertainty = false;
  const std::string log_path = (std::filesystem::temp_directory_path() /
                                fmt::format("aerobpm_step1_{}_{}_{}_{}.csv", yield, linearity_tolerance, per_law, ::getpid()))
                                   .string();
  std::filesystem::remove(log_path);
  EvaluationLog log(log_path, "step1", log_columns(p.model.bond_law));
  CalibrationResult r = calibrate(p, spec, log);
  std::filesystem::remove(log_path);
  std::printf("eps_y %.3g, window %.3g-%.3g %%: elastic step 1 E_b %+.2f %%, after %d check round(s) %+.2f %%\n",
              yield, 100 * r.modulus_window.from, 100 * r.modulus_window.to,
              100 * (r.elastic_bond_youngs / 20e6 - 1), r.consistency_rounds, 100 * (r.model.bond_youngs / 20e6 - 1));
  return r;
}

Specimen small_specimen() {
  return generate(load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml"));
}
}  // namespace

TEST_CASE("step 1: E_b within 1 % of the truth for yield strains of 2 %, 2.5 % and 3 %", "[modulus][calibration]") {
  const Specimen specimen = small_specimen();
  for (const double yield : {0.02, 0.025, 0.03}) {
    const CalibrationResult r = step1_from_synthetic(specimen, yield, CalibrationSpec{}.linearity_tolerance);
    INFO("yield strain " << yield << ": E_b " << r.model.bond_youngs);
    CHECK(r.modulus_window.to < 0.04);  // the curve bends inside the paper's window: the window was cut
    CHECK(std::abs(r.model.bond_youngs / 20e6 - 1.0) <= 0.01);
    CHECK(std::abs(r.law_modulus / r.measured_modulus - 1.0) <= CalibrationSpec{}.modulus_tolerance);
  }
}

// The paper's fixed 1-4 % window over a curve that collapses at 3.4 % strain: the elastic step 1 is far off
// (its slope over the window is a quarter below the elastic one), and the check of the fitted law brings E_b back.
TEST_CASE("step 1: over the fixed window, the check of the fitted law removes the elastic step's bias",
          "[modulus][calibration]") {
  const CalibrationResult r = step1_from_synthetic(small_specimen(), 0.03, 0.0);
  CHECK(r.modulus_window.to == 0.04);
  CHECK(std::abs(r.elastic_bond_youngs / 20e6 - 1.0) > 0.05);
  CHECK(r.consistency_rounds >= 1);
  CHECK(std::abs(r.model.bond_youngs / 20e6 - 1.0) <= 0.01);
}

// E_b tied to each law: the law is loaded through the window as the full runs load it, so at the true law the
// window run is the synthetic curve's own start, and E_b comes back to within the window modulus's own scatter
// between nearby E_b (0.1-0.2 % where bonds yield inside the window, at this speed), also over the fixed window
// where the elastic step 1 is 29-51 % off and the paper's route needs check rounds.
TEST_CASE("step 2 with E_b tied to each law: at the true law E_b comes back within 0.25 %, no check rounds",
          "[modulus][calibration]") {
  const Specimen specimen = small_specimen();
  for (const double linearity : {CalibrationSpec{}.linearity_tolerance, 0.0})
    for (const double yield : {0.02, 0.03}) {
      const CalibrationResult r = step1_from_synthetic(specimen, yield, linearity, true);
      INFO("yield strain " << yield << ", linearity tolerance " << linearity << ": E_b " << r.model.bond_youngs);
      CHECK(r.modulus_per_law);
      CHECK(r.consistency_rounds == 0);
      CHECK(std::abs(r.model.bond_youngs / 20e6 - 1.0) <= 2.5e-3);
      if (linearity == 0.0) CHECK(std::abs(r.elastic_bond_youngs / 20e6 - 1.0) > 0.2);
    }
}
