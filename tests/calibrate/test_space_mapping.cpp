// Output space mapping (calibrate/space_mapping.hpp): the corrected target, the mapping's steps against a fine
// model that is the coarse one, the refinement finding the mapped point in the log, a resumed run, the config.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibrate/calibration_job.hpp"
#include "calibrate/cost.hpp"
#include "calibrate/space_mapping.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
CurveBranch branch(std::vector<double> strain, std::vector<double> stress) { return {strain, stress, {}}; }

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
}  // namespace

TEST_CASE("space mapping: the coarse curve against the corrected target costs what the fine curve costs against "
          "the measured one", "[space_mapping]") {
  MeasuredCurve m;
  m.path = "measured";
  m.curve = curve(1e6, 2e6, 0.25, 200);
  const Curve fine = curve(0.9e6, 2.6e6, 0.22, 37), coarse = curve(1.1e6, 1.5e6, 0.28, 53);
  const std::size_t grid = 2001;
  const MeasuredCurve t = corrected_target(m, fine, coarse, grid);
  const CostTerms corrected = curve_distance(t.curve, coarse, grid), direct = curve_distance(m.curve, fine, grid);
  CHECK(corrected.load == Approx(direct.load).epsilon(1e-12));
  CHECK(corrected.unload == Approx(direct.unload).epsilon(1e-12));
  CHECK(direct.load > 0.0);
  // Below the measured residual strain the target's unloading branch is the correction alone (M is 0 there).
  CHECK(branch_value(t.curve.unload, 0.1, true) ==
        Approx(-(branch_value(fine.unload, 0.1, true) - branch_value(coarse.unload, 0.1, true))));
  // Without a discrepancy the target is the measured curve.
  const MeasuredCurve same = corrected_target(m, fine, fine, grid);
  CHECK(curve_distance(same.curve, m.curve, grid).total() == Approx(0.0).margin(1e-9 * curve_area(m.curve, grid)));
  CHECK(same.curve.unload.strain.front() == m.curve.unload.strain.front());
  CHECK(same.curve.unload.strain.back() == 0.0);
}

TEST_CASE("space mapping: with the fine model the coarse one, each step's fine cost is its coarse cost, the "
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
  auto coarse = std::make_shared<CoarseModel>();
  coarse->specimens = p.specimens;
  coarse->compression = p.compression;
  coarse->spec.max_iterations = 3;
  coarse->spec.refine_evaluations = 6;
  coarse->log_folder = (folder / "space_mapping").string();
  coarse->fingerprint = "space-mapping-test";
  coarse->columns = log_columns(p.model.bond_law);
  p.coarse = coarse;

  CalibrationSpec spec;
  spec.global_points = 0, spec.starts = 1, spec.loading_first = false;
  spec.lower = {0.005, -3.0, 1.0}, spec.upper = {0.2, -0.01, 300.0};
  spec.max_evaluations = 16, spec.ftol_rel = 1e-2, spec.restarts = 0, spec.noise_samples = 0;
  spec.assess_uncertainty = false;
  const auto run = [&] {
    EvaluationLog log((folder / "log.csv").string(), "space-mapping-test", log_columns(p.model.bond_law));
    return std::pair{calibrate(p, spec, log), log.entries()};
  };
  const auto [r, rows] = run();
  REQUIRE(r.mapping.size() >= 2);
  // The same specimen, speed, window and E_b tie: the fine curve at the first coarse optimum is the coarse one.
  CHECK(r.mapping[0].fine_cost == r.mapping[0].coarse_cost);
  int mapped = 0;
  for (const Evaluation& e : rows) mapped += e.stage == kMappingStage;
  CHECK(mapped == int(r.mapping.size()) - (r.mapping_converged ? 1 : 0));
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
