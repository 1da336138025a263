// Output space mapping (calibrate/space_mapping.hpp): the corrected target, the mapping's steps against a fine
// model that is the coarse one, the refinement finding the mapped point in the log, a resumed run, the config.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "calibrate/calibration_job.hpp"
#include "calibrate/cost.hpp"
#include "calibrate/space_mapping.hpp"
#include "calibrate/uncertainty.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
// A load/unload curve: stress a e + b e^2 up to 0.4, unloading linearly to a residual strain r.
Curve curve(double a, double b, double r, int points) {
  Curve c;
  for (int i = 0; i <= points; ++i) {
    const double e = 0.4 * i / points;
    c.load.strain.push_back(e), c.load.stress.push_back(a * e + b * e * e);
  }
  const double top = c.load.stress.back();
  for (int i = 0; i <= points; ++i) {
    const double e = 0.4 - (0.4 - r) * i / points;
    c.unload.strain.push_back(e), c.unload.stress.push_back(top * (e - r) / (0.4 - r));
  }
  return c;
}

// A coarse model of the aerogel law with its logs in folder/space_mapping.
std::shared_ptr<CoarseModel> coarse_model(std::vector<Specimen> specimens, const CompressionSpec& compression,
                                          const std::filesystem::path& folder, const std::string& fingerprint) {
  auto coarse = std::make_shared<CoarseModel>();
  coarse->specimens = std::move(specimens);
  coarse->compression = compression;
  coarse->log_folder = (folder / kSpaceMappingFolder).string();
  coarse->fingerprint = fingerprint;
  coarse->columns = log_columns(AerogelLaw{});
  return coarse;
}
}  // namespace

TEST_CASE("space mapping: the corrected coarse curve is the fine one at the point of the correction and at each "
          "moved point, on the cost's grid", "[space_mapping]") {
  MeasuredCurve m;
  m.path = "measured";
  m.curve = curve(1e6, 2e6, 0.25, 200);
  const std::size_t grid = 2001;
  const double end = 0.4;
  const std::vector<double> x0 = {0.03, -0.3}, steps = {0.0015, 0.015};
  const Curve fine = curve(0.9e6, 2.6e6, 0.22, 37), coarse = curve(1.1e6, 1.5e6, 0.28, 53);
  const std::vector<Curve> fine_moved = {curve(0.95e6, 2.6e6, 0.23, 37), curve(0.9e6, 2.9e6, 0.21, 41)};
  const std::vector<Curve> coarse_moved = {curve(1.12e6, 1.6e6, 0.27, 53), curve(1.1e6, 1.2e6, 0.29, 29)};
  const CurveCorrection c = first_order_correction(x0, steps, fine, coarse, fine_moved, coarse_moved, end, grid);
  const auto same = [&](const Curve& a, const Curve& b) {
    const CostTerms d = curve_distance(m.curve, a, grid), e = curve_distance(m.curve, b, grid);
    CHECK(d.load == Approx(e.load).epsilon(1e-12));
    CHECK(d.unload == Approx(e.unload).epsilon(1e-12));
  };
  same(c.apply(coarse, x0), fine);
  same(c.apply(coarse_moved[0], {x0[0] + steps[0], x0[1]}), fine_moved[0]);
  same(c.apply(coarse_moved[1], {x0[0], x0[1] + steps[1]}), fine_moved[1]);
  CHECK(curve_distance(m.curve, fine, grid).load > 0.0);
  // Below the coarse curve's residual strain the corrected unloading branch is the fine one (0 in the coarse).
  CHECK(branch_value(c.apply(coarse, x0).unload, 0.23, true) == Approx(branch_value(fine.unload, 0.23, true)));
  CHECK_THROWS_AS(c.apply(coarse, {x0[0]}), std::logic_error);
  // Without an unloading branch to compare with, the corrected curve has none (it would add its area to the cost).
  const CurveCorrection loading = first_order_correction(x0, steps, fine, coarse, fine_moved, coarse_moved, end, grid,
                                                         false);
  CHECK(loading.apply(coarse, x0).unload.empty());
  // Halfway along a step, halfway between the two slopes' ends (the correction is linear in x).
  const Curve half = c.apply(coarse, {x0[0] + 0.5 * steps[0], x0[1]});
  const double e = 0.31;
  CHECK(branch_value(half.load, e, false) ==
        Approx(branch_value(fine.load, e, false) +
               0.5 * ((branch_value(fine_moved[0].load, e, false) - branch_value(fine.load, e, false)) -
                      (branch_value(coarse_moved[0].load, e, false) - branch_value(coarse.load, e, false)))));
}

TEST_CASE("space mapping: with the fine model the coarse one, the first step's fine cost is its coarse cost, the "
          "refinement finds the mapped point in the log, and a rerun replays it to the same bits",
          "[space_mapping]") {
  const std::string preset = std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml";
  CalibrationProblem p;
  p.specimens.push_back(generate(load_generator_spec(preset)));
  p.model.bond_youngs = 20e6;
  p.model.bond_law = AerogelLaw{0.04, -0.4, 25.0};
  p.compression.punch_speed = 4.0;
  p.compression.slow_strain = 0.0;
  p.measured.path = "synthetic";
  p.measured.curve = run_compression(p.specimens[0], p.model, p.compression).curve;
  p.model.bond_law = AerogelLaw{0.035, -0.3, 30.0};
  const auto folder = std::filesystem::temp_directory_path() / ("aerobpm_space_mapping_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  auto coarse = coarse_model(p.specimens, p.compression, folder, "space-mapping-test");
  coarse->spec.max_iterations = 2;
  coarse->spec.refine_evaluations = 6;
  p.coarse = coarse;

  CalibrationSpec spec;
  spec.global_points = 0, spec.starts = 1, spec.loading_first = false;
  spec.lower = {0.005, -3.0, 1.0}, spec.upper = {0.2, -0.01, 300.0};
  spec.max_evaluations = 12, spec.ftol_rel = 1e-2, spec.restarts = 0, spec.noise_samples = 0;
  spec.assess_uncertainty = false;
  const auto run = [&] {
    EvaluationLog log((folder / "log.csv").string(), "space-mapping-test", log_columns(p.model.bond_law));
    return std::pair{calibrate(p, spec, log), log.entries()};
  };
  const auto [r, rows] = run();
  REQUIRE(r.mapping.size() >= 2);
  // The same specimen, speed, window and E_b tie: the fine curve at the first coarse optimum is the coarse one.
  CHECK(r.mapping[0].fine_cost == r.mapping[0].coarse_cost);
  // Each step that did not converge ran x_k and its n moved points on the fine model, each point logged once (a
  // coarse optimum may be a point moved before: the first simplex's vertices are moved as the slopes' points are).
  int mapped = 0, runs = 0;
  for (const Evaluation& e : rows) mapped += e.stage == kMappingStage;
  for (const MappingStep& m : r.mapping) {
    const bool last = &m == &r.mapping.back();
    CHECK(m.fine_runs == (std::isnan(m.fine_cost) ? 0 : last && !r.mapping_converged ? 1 : 4));
    runs += m.fine_runs;
  }
  CHECK(mapped <= runs);
  CHECK(mapped >= runs - int(r.mapping.size()));
  // The refinement starts from the best mapped point, whose cost the log holds: its first simplex vertex is not
  // run again, and the refinement never ends above it.
  const MappingStep* best = &r.mapping[0];
  for (const MappingStep& m : r.mapping)
    if (m.fine_cost < best->fine_cost) best = &m;
  CHECK(r.start == best->x);
  CHECK(r.start_cost.total() == best->fine_cost);
  CHECK(r.best_cost.total() <= best->fine_cost);
  CHECK(r.replayed == 0);
  for (const Evaluation& e : rows) CHECK_FALSE((e.stage == "simplex" && e.params[1] == r.start[0] &&
                                                e.params[2] == r.start[1] && e.params[3] == r.start[2]));

  const auto [again, rows_again] = run();
  CHECK(again.fitted == r.fitted);
  CHECK(again.best_cost.total() == r.best_cost.total());
  CHECK(rows_again.size() == rows.size());
  CHECK(again.replayed == again.evaluations - 1);  // all but the first, the mapping's row
  std::filesystem::remove_all(folder);
}

TEST_CASE("space mapping: its table is refused with joint curves and without specimens, its keys by range",
          "[space_mapping]") {
  const auto d = std::filesystem::temp_directory_path() / ("aerobpm_space_mapping_config_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  const std::string source = AEROBPM_SOURCE_DIR;
  const auto write = [&](const std::string& name, const std::string& mapping) {
    std::ifstream in(source + "/configs/calibration/alginate_5gL_material.toml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const std::size_t at = s.find("[calibration.space_mapping]");
    const std::size_t end = s.find("[calibration.bounds]");
    REQUIRE(at != std::string::npos);
    REQUIRE(end != std::string::npos);
    s = s.substr(0, at) + mapping + "\n" + s.substr(end);
    for (const char* rel : {"../specimens/", "../curves/"}) {
      for (std::size_t k = s.find(rel); k != std::string::npos; k = s.find(rel, k + 1))
        s.replace(k, 3, source + "/configs/");
    }
    std::ofstream(d / name) << s;
    return (d / name).string();
  };
  const std::string specimen = "[calibration.space_mapping.specimen]\nconfig = \"../specimens/cg_1k.toml\"\n"
                               "seeds = [1]\n";
  const CalibrationJob ok = read_calibration_job(write("ok.toml", "[calibration.space_mapping]\n" + specimen));
  REQUIRE(ok.space_mapping);
  CHECK(ok.space_mapping->spec.punch_speed == MappingSpec{}.punch_speed);
  // The coarse specimens' config is an input of the log; the mapping's stop criteria and budget are not part of
  // the fingerprint (a stopped run continues with more), its correction's step is.
  bool coarse_input = false;
  for (const LogInput& in : ok.inputs) coarse_input |= in.role == "coarse_specimen_config";
  CHECK(coarse_input);
  const std::string fp = calibration_fingerprint(ok);
  CHECK(calibration_fingerprint(read_calibration_job(write(
            "more.toml", "[calibration.space_mapping]\nmax_iterations = 9\nxtol_rel = 0.01\nrefine_evaluations = 40\n" +
                             specimen))) == fp);
  CHECK(calibration_fingerprint(read_calibration_job(
            write("step.toml", "[calibration.space_mapping]\njacobian_step = 0.1\n" + specimen))) != fp);
  CHECK_THROWS_WITH(read_calibration_job(write("none.toml", "[calibration.space_mapping]\nmax_iterations = 3\n")),
                    Catch::Contains("none.toml") && Catch::Contains("[calibration.space_mapping]") &&
                        Catch::Contains("specimen"));
  CHECK_THROWS_WITH(
      read_calibration_job(write("range.toml", "[calibration.space_mapping]\nmax_iterations = 0\n" + specimen)),
      Catch::Contains("max_iterations") && Catch::Contains("[1, 50]"));
  CHECK_THROWS_WITH(read_calibration_job(write("joint.toml", "[calibration.space_mapping]\n" + specimen +
                                                                 "\n[[calibration.curve]]\nmeasured_curve = "
                                                                 "\"../curves/alginate_5gL.csv\"\n")),
                    Catch::Contains("[[calibration.curve]]"));
  std::filesystem::remove_all(d);
}

// A known point of a fine model (two 300-particle specimens at 1 m/s) recovered through a coarse one (another
// 300-particle specimen at 4 m/s, whose curves differ from the fine ones by more than the fit's tolerance): the
// recovery test's first point and start (test_recovery.cpp), in fewer fine evaluations than the fine model's own
// calibration from the same start.
TEST_CASE("space mapping: a known point of the fine model recovered through a coarse model", "[space_mapping][slow]") {
  const std::string preset = std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/cg_300.toml";
  const auto specimen = [&](std::uint64_t seed) {
    GeneratorSpec g = load_generator_spec(preset);
    g.seed = seed;
    return generate(g);
  };
  const std::vector<double> truth = {0.0352, -0.3, 30.0};
  CalibrationProblem p;
  p.specimens = {specimen(1), specimen(2)};
  p.model.bond_youngs = 20e6;
  p.model.bond_law = AerogelLaw{truth[0], truth[1], truth[2]};
  p.compression.punch_speed = 1.0;
  p.compression.slow_strain = 0.0;
  p.measured.path = "synthetic";
  p.measured.curve = run_compression_ensemble(p.specimens, p.model, p.compression).mean;
  p.model.bond_law = AerogelLaw{0.025, -0.5, 15.0};
  const auto folder = std::filesystem::temp_directory_path() / ("aerobpm_space_mapping_known_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  auto coarse = coarse_model({specimen(3)}, p.compression, folder, "space-mapping-known");
  coarse->compression.punch_speed = 4.0;
  coarse->spec.refine_evaluations = 100;
  coarse->spec.refine_step = 0.05;
  p.coarse = coarse;

  CalibrationSpec spec;
  spec.fit_modulus = false;
  spec.global_points = 0, spec.starts = 1;
  spec.lower = {0.005, -3.0, 1.0}, spec.upper = {0.2, -0.01, 300.0};
  spec.xtol_rel = 1e-3, spec.ftol_rel = 1e-3, spec.max_evaluations = 250;
  spec.posterior_runs = 0;
  // The runs of the search: the mapping's, the start's noise, the simplex's (not the assessment's).
  const auto fine_runs = [&](const EvaluationLog& log) {
    int n = 0;
    for (const Evaluation& e : log.entries())
      n += e.stage == kMappingStage || e.stage == "simplex" || (e.stage == "noise" && e.index <= spec.noise_samples);
    return n;
  };
  const auto report = [&](const char* route, const CalibrationResult& r, int fine) {
    const auto& x = r.fitted;
    std::string verdicts;
    for (const ParameterInterval& i : r.intervals) verdicts += std::string(" ") + to_string(i.verdict);
    std::printf("%s: %d fine evaluations to the optimum (the start's noise included), stopped: %s; recovered (%.6g, "
                "%.6g, %.6g): errors %+.3f %%, %+.3f %%, %+.3f %%; cost %.4g MPa; verdicts%s\n",
                route, fine, r.stop_reason.c_str(), x[0], x[1], x[2], 100 * (x[0] / truth[0] - 1),
                100 * (x[1] / truth[1] - 1), 100 * (x[2] / truth[2] - 1), r.best_cost.total() * 1e-6,
                verdicts.c_str());
    // Each parameter within its tolerance, or called "not determined" (the recovery sweep's rule).
    const double tolerance[] = {0.02, 0.05, 0.05};
    REQUIRE(r.intervals.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
      INFO(r.names[k] << ": " << x[k] << " against the truth " << truth[k]);
      CHECK((std::abs(x[k] / truth[k] - 1.0) <= tolerance[k] ||
             r.intervals[k].verdict == Determination::not_determined));
    }
    CHECK(r.stop_reason.find("maximum number of evaluations") == std::string::npos);
  };
  EvaluationLog log((folder / "log.csv").string(), "space-mapping-known", log_columns(p.model.bond_law));
  const CalibrationResult r = calibrate(p, spec, log);
  for (const MappingStep& m : r.mapping)
    std::printf("  step: (%.6g, %.6g, %.6g) coarse %.4g MPa in %d, moved %.3g, fine %.4g MPa\n", m.x[0], m.x[1],
                m.x[2], m.coarse_cost * 1e-6, m.coarse_evaluations, m.moved, m.fine_cost * 1e-6);
  CHECK(r.mapping_converged);
  const int mapped = fine_runs(log);
  report("space mapping", r, mapped);

  p.coarse = nullptr;
  EvaluationLog direct_log((folder / "direct.csv").string(), "space-mapping-direct", log_columns(p.model.bond_law));
  const CalibrationResult direct = calibrate(p, spec, direct_log);
  const int direct_runs = fine_runs(direct_log);
  report("the fine model alone", direct, direct_runs);
  CHECK(mapped < direct_runs);
  std::filesystem::remove_all(folder);
}
