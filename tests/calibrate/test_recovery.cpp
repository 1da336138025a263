// The recovery check: a synthetic "measured" curve is made from known bond law parameters on a small specimen;
// the calibration, started elsewhere, must find them again. Two known points, far apart; each runs in a few
// minutes on one core, and ctest runs them side by side.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "calibrate/assessment.hpp"
#include "calibrate/calibration.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
struct Recovery {
  std::vector<double> truth, start;
  CalibrationResult result;
};

// Only the parameters `fit` (indices of the law's) vary; the others are held at the truth.
Recovery recover(const std::vector<double>& truth, const std::vector<double>& start, const std::string& tag,
                 const std::vector<std::size_t>& fit = {0, 1, 2}, int posterior_runs = CalibrationSpec{}.posterior_runs) {
  CalibrationProblem p;
  p.specimens.push_back(generate(load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml")));
  p.model.bond_youngs = 20e6;
  p.model.bond_law = AerogelLaw{truth[0], truth[1], truth[2]};
  // The synthetic curve is made at the same speed, so the runs need not be quasi-static; but much faster runs
  // are dynamic enough to give the cost spurious flat valleys (docs/identifiability.md).
  p.compression.punch_speed = 4.0;
  p.compression.slow_strain = 0.0;  // no slow elastic start: here the curves need not be quasi-static
  p.measured.path = "synthetic";
  p.measured.curve = run_compression(p.specimens[0], p.model, p.compression).curve;
  p.model.bond_law = AerogelLaw{start[0], start[1], start[2]};

  CalibrationSpec spec;
  spec.fit_modulus = false;  // E_b is known here; step 1 has its own test (test_modulus_step.cpp)
  // From the given start only: these points test the simplex; the global phase is the recovery sweep's.
  spec.global_points = 0, spec.starts = 1;
  const std::vector<double> lower = {0.005, -3.0, 1.0}, upper = {0.2, -0.01, 300.0};
  spec.fit = fit;
  for (std::size_t k : fit) spec.lower.push_back(lower[k]), spec.upper.push_back(upper[k]);
  spec.xtol_rel = 1e-3;
  spec.ftol_rel = 1e-3;
  spec.max_evaluations = 250;
  spec.posterior_runs = posterior_runs;
  const std::string log_path = (std::filesystem::temp_directory_path() / ("aerobpm_recovery_" + tag + "_" + std::to_string(::getpid()) + ".csv")).string();
  std::filesystem::remove(log_path);
  EvaluationLog log(log_path, "recovery-" + tag, log_columns(p.model.bond_law));
  Recovery r{truth, start, calibrate(p, spec, log)};
  // Every row's key holds E_b and all three law parameters: the held ones at their values.
  for (const Evaluation& e : log.entries())
    for (std::size_t k = 0; k < 3; ++k)
      if (std::find(fit.begin(), fit.end(), k) == fit.end()) CHECK(e.params[k + 1] == start[k]);
  std::filesystem::remove(log_path);
  return r;
}

void check(const Recovery& r) {
  const auto& x = r.result.fitted;
  std::printf("recovered (%.6g, %.6g, %.6g) for the truth (%.6g, %.6g, %.6g): errors %+.3f %%, %+.3f %%, %+.3f %%; "
              "cost %.4g -> %.4g MPa (x%.0f) in %d evaluations\n",
              x[0], x[1], x[2], r.truth[0], r.truth[1], r.truth[2], 100 * (x[0] / r.truth[0] - 1),
              100 * (x[1] / r.truth[1] - 1), 100 * (x[2] / r.truth[2] - 1), r.result.start_cost.total() * 1e-6,
              r.result.best_cost.total() * 1e-6, r.result.start_cost.total() / r.result.best_cost.total(),
              r.result.evaluations);
  INFO("fitted " << x[0] << ", " << x[1] << ", " << x[2] << " after " << r.result.evaluations
                 << " evaluations; cost " << r.result.start_cost.total() << " -> " << r.result.best_cost.total());
  CHECK(std::abs(x[0] / r.truth[0] - 1.0) <= 0.02);
  CHECK(std::abs(x[1] / r.truth[1] - 1.0) <= 0.05);
  CHECK(std::abs(x[2] / r.truth[2] - 1.0) <= 0.05);
  // Stopped by a tolerance or the noise criterion, not the budget. (The cost ratio is no criterion: a true
  // recovery stopped by the noise has ended 76x below its start, false valleys 18x and 57x, docs/calibration.md.)
  CHECK(r.result.stop_reason.find("maximum number of evaluations") == std::string::npos);
  // The intervals bound the largest of the noise threshold, the simplex's own tolerance (ftol_rel 1e-3 here) and
  // the replicate level less the cost; a recovered point fits within that level (the same specimen and speed).
  REQUIRE(r.result.optimum_noise);
  REQUIRE(r.result.replicate);
  const double level = replicate_level(*r.result.replicate, *r.result.optimum_noise);
  CHECK(r.result.interval_threshold == std::max({r.result.optimum_noise->threshold(), 1e-3 * r.result.best_cost.total(),
                                                 level - r.result.best_cost.total()}));
  CHECK(r.result.within_replicate);
  // The posterior (posterior.hpp): the truth inside every parameter's 90 % credible interval, which the region
  // holds; the surrogate's chi^2 at fresh runs close to theirs.
  REQUIRE(r.result.posterior);
  const Posterior& post = r.result.posterior->posterior;
  for (std::size_t k = 0; k < post.parameters.size(); ++k) {
    const ParameterPosterior& q = post.parameters[k];
    std::printf("posterior %s: mean %.6g, median %.6g, 90 %% [%.6g, %.6g]%s; region [%.6g, %.6g]\n", q.name.c_str(),
                q.mean, q.median, q.lower, q.upper, q.reaches_edge ? " cut" : "", post.region.lower[k],
                post.region.upper[k]);
    INFO(q.name << ": truth " << r.truth[k] << ", 90 % interval [" << q.lower << ", " << q.upper << "]");
    CHECK(q.lower <= r.truth[k]);
    CHECK(q.upper >= r.truth[k]);
  }
  std::printf("model error %.4g MPa, rho %.3f, N_eff %.3g of %zu, surrogate rms %.4g MPa\n", post.model_error * 1e-6,
              post.autocorrelation, post.effective_points, post.data_points, post.surrogate_rms * 1e-6);
  // Where the posterior puts its mass, fresh runs differ from the surrogate by what its fit says they should
  // (their realisation noise and the fit's error), within half as much again.
  for (const PosteriorCheck& c : r.result.posterior->checks) {
    std::printf("check: rms %.4g MPa (expected %.4g MPa)\n", c.rms * 1e-6, post.prediction_rms * 1e-6);
    CHECK(c.rms < 1.5 * post.prediction_rms);
  }
  std::printf("posterior: %d runs in %d pass(es)\n", r.result.posterior->runs, r.result.posterior->passes);
}
}  // namespace

TEST_CASE("recovery: the paper's parameters (3.52 %, -0.3, 30) from (2.5 %, -0.5, 15)", "[recovery]") {
  check(recover({0.0352, -0.3, 30.0}, {0.025, -0.5, 15.0}, "paper"));
}

// Far from the first: eps_y +28 %, beta +67 %, alpha -33 %. Points tried before it and their failures are in
// docs/identifiability.md.
TEST_CASE("recovery: a second point (4.5 %, -0.5, 20) from (3.5 %, -0.35, 28)", "[recovery]") {
  check(recover({0.045, -0.5, 20.0}, {0.035, -0.35, 28.0}, "second"));
}


// A partial fit: eps_y alone, beta and alpha held at their true values (the log still keys every row by all
// three, so that the log of a partial fit cannot be replayed by a fit of other parameters).
TEST_CASE("recovery: eps_y alone (3.52 %) from 2.5 %, beta and alpha held", "[recovery]") {
  // No posterior: the partial fit is about the log's keys, and check() (which asks for one) is not called.
  const Recovery r = recover({0.0352, -0.3, 30.0}, {0.025, -0.3, 30.0}, "partial", {0}, 0);
  REQUIRE(r.result.fitted.size() == 1);
  CHECK(std::abs(r.result.fitted[0] / 0.0352 - 1.0) <= 0.02);
  CHECK(r.result.stop_reason.find("maximum number of evaluations") == std::string::npos);
}

// Stability of the answer: a start moved by 1e-9 (relative) is another realisation of the same calibration; its
// optimum must lie within the intervals the first run reports (where it reports one), and the first's within the
// second's. Slow: two calibrations of the first point.
TEST_CASE("recovery: a start perturbed by 1e-9 lands within the reported intervals", "[recovery][slow]") {
  const std::vector<double> start = {0.025, -0.5, 15.0};
  std::vector<double> moved = start;
  for (double& v : moved) v *= 1.0 + 1e-9;
  const Recovery a = recover({0.0352, -0.3, 30.0}, start, "stable_a");
  const Recovery b = recover({0.0352, -0.3, 30.0}, moved, "stable_b");
  REQUIRE(a.result.intervals.size() == 3);
  REQUIRE(b.result.intervals.size() == 3);
  int bounded = 0;
  for (std::size_t k = 0; k < 3; ++k)
    for (const auto& [from, to] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
      const ParameterInterval& iv = from->result.intervals[k];
      const double v = to->result.fitted[k];
      std::printf("%s: %.6g in [%s, %s] (%s)\n", iv.name.c_str(), v,
                  iv.lower ? std::to_string(*iv.lower).c_str() : "-", iv.upper ? std::to_string(*iv.upper).c_str() : "-",
                  to_string(iv.verdict));
      if (iv.lower) {
        CHECK(v >= *iv.lower);
        ++bounded;
      }
      if (iv.upper) {
        CHECK(v <= *iv.upper);
        ++bounded;
      }
    }
  CHECK(bounded > 0);  // at least one parameter is determined, else the test would check nothing
}
