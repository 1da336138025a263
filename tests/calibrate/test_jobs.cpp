// The logic behind the calibrate, predict, profile and study commands, without their long runs: what a config
// means, what the log's fingerprint covers, what the reports say.
#include <catch2/catch.hpp>

#include "tests/scratch.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "calibrate/calibration_job.hpp"
#include "calibrate/fidelity_study.hpp"
#include "calibrate/prediction_job.hpp"
#include "calibrate/profile.hpp"
#include "experiments/compression_job.hpp"
#include "io/config.hpp"

using namespace aerobpm;
using namespace aerobpm::testing;
namespace fs = std::filesystem;

namespace {
const std::string kSource = AEROBPM_SOURCE_DIR;
}  // namespace

TEST_CASE("the log's fingerprint covers the config, the curve, the start model and the initial step",
          "[calibration]") {
  const std::string config = kSource + "/tests/data/calibrate_resume.toml";
  const CalibrationJob plain = read_calibration_job(config);
  CHECK(calibration_fingerprint(plain) == calibration_fingerprint(read_calibration_job(config)));
  CalibrationOverrides step;
  step.initial_step = 0.02;
  CalibrationOverrides nan_step;
  nan_step.initial_step = std::nan("");
  CHECK_THROWS_WITH(read_calibration_job(config, nan_step),
                    Catch::Contains("--initial-step") && Catch::Contains("initial_step"));
  CHECK(calibration_fingerprint(read_calibration_job(config, step)) != calibration_fingerprint(plain));
  CalibrationJob other_start = plain;
  other_start.start_model_text = "[model]\n";
  CHECK(calibration_fingerprint(other_start) != calibration_fingerprint(plain));
  CalibrationOverrides out;
  out.output = "elsewhere";  // where the results go does not change the costs
  CHECK(calibration_fingerprint(read_calibration_job(config, out)) == calibration_fingerprint(plain));
  CHECK(read_calibration_job(config, out).log_path() == "elsewhere/log.csv");
}

// A test without unloading is fitted to the loading branch: a loading-only curve is accepted then (and refused
// otherwise, with its file named), and a curve with both branches loses its unloading one.
TEST_CASE("calibration without unloading: the loading branch alone is fitted, a loading-only curve accepted",
          "[calibration]") {
  const fs::path d = scratch("loading_only");
  std::string curve = "strain,stress_MPa,branch\n";
  for (int k = 0; k <= 20; ++k) curve += fmt::format("{},{},load\n", 0.02 * k, 0.05 * k);
  write(d / "load.csv", curve);
  const std::string config = fmt::format(
      "[specimen]\nconfig = \"{}/configs/specimens/cg_300.toml\"\nseeds = [1]\n[compression]\nunload = {}\n"
      "[calibration]\nmeasured_curve = \"{}\"\n", kSource, "{}", "{}");
  write(d / "without.toml", fmt::format(fmt::runtime(config), "false", (d / "load.csv").string()));
  CHECK(read_calibration_job((d / "without.toml").string()).measured.curve.unload.empty());
  write(d / "both.toml", fmt::format(fmt::runtime(config), "false", kSource + "/configs/curves/alginate_5gL.csv"));
  const CalibrationJob both = read_calibration_job((d / "both.toml").string());
  CHECK(both.measured.curve.unload.empty());
  CHECK(both.measured.curve.load.size() > 10);
  write(d / "with.toml", fmt::format(fmt::runtime(config), "true", (d / "load.csv").string()));
  CHECK_THROWS_WITH(read_calibration_job((d / "with.toml").string()),
                    Catch::Contains("load.csv") && Catch::Contains("unloading branch"));
  fs::remove_all(d);
}

TEST_CASE("predict: the paper's Eq. 1 without data, the reference density from the calibration curve",
          "[prediction]") {
  const fs::path d = scratch("predict_config");
  write(d / "fitted.toml", "[model]\nbond_youngs_modulus_MPa = 16.0\n[fit]\nmeasured_curve = \"" + kSource +
                               "/configs/curves/alginate_5gL.csv\"\n");
  write(d / "p.toml", "[prediction]\nmodel = \"fitted.toml\"\n[[prediction.target]]\nname = \"a\"\n"
                      "density_kg_m3 = 40.0\n");
  const ConfigTable root = ConfigTable::load((d / "p.toml").string());
  const PredictionConfig c = read_prediction_config(root, d.string(), "");
  CHECK(c.law.a == -11.25);
  CHECK(c.law.b == 3.11);
  CHECK(c.power_law_data.empty());
  CHECK(c.reference_density == Approx(66.3).margin(1.0));  // the 5 g/L curve's density header
  REQUIRE(c.targets.size() == 1);
  CHECK(c.targets[0].density == 40.0);

  write(d / "none.toml", "[prediction]\nmodel = \"fitted.toml\"\n");
  CHECK_THROWS_WITH(read_prediction_config(ConfigTable::load((d / "none.toml").string()), d.string(), ""),
                    Catch::Contains("nothing to predict"));
  write(d / "nomodel.toml", "[[prediction.target]]\nname = \"a\"\ndensity_kg_m3 = 40.0\n");
  CHECK_THROWS_WITH(read_prediction_config(ConfigTable::load((d / "nomodel.toml").string()), d.string(), ""),
                    Catch::Contains("no calibrated model"));
  write(d / "given.toml", "[prediction]\nmodel = \"fitted.toml\"\n[prediction.power_law]\na = -10.5\nb = 3.5\n"
                          "[[prediction.target]]\nname = \"a\"\ndensity_kg_m3 = 40.0\n");
  const PredictionConfig given = read_prediction_config(ConfigTable::load((d / "given.toml").string()), d.string(), "");
  CHECK((given.law.a == -10.5 && given.law.b == 3.5));
  write(d / "falling.toml", "[prediction]\nmodel = \"fitted.toml\"\n[prediction.power_law]\nb = -3.11\n"
                            "[[prediction.target]]\nname = \"a\"\ndensity_kg_m3 = 40.0\n");
  CHECK_THROWS_WITH(read_prediction_config(ConfigTable::load((d / "falling.toml").string()), d.string(), ""),
                    Catch::Contains("falling.toml: [prediction.power_law] b (line 4): value -3.11 is outside") &&
                        Catch::Contains("the valid range [0.1, 20]"));
  fs::remove_all(d);
}

TEST_CASE("predict: densities outside the Eq. 1 data are flagged as extrapolated, the reference included",
          "[prediction]") {
  PredictionConfig c;
  c.reference_density = 66.3;
  c.targets = {{"inside", 50.0, ""}, {"light", 20.0, ""}, {"edge", 44.0, ""}};
  CHECK(extrapolated_densities(c).empty());  // a and b given: no data range to check against
  c.data_densities = {{44.0, 60.0}};
  CHECK(extrapolated_densities(c) ==
        std::vector<std::string>{"the reference (66.3 kg/m^3)", "light (20 kg/m^3)"});
  const std::string md = prediction_report(c, {});
  CHECK(md.find("**Extrapolated** beyond the densities of the Eq. 1 data (44 to 60 kg/m^3)") != std::string::npos);
}

TEST_CASE("prediction.md has a row per target, with distances only where a curve was measured", "[prediction]") {
  PredictionConfig c;
  c.model_file = "fitted.toml";
  c.reference_density = 66.3;
  PredictionItem with, without;
  with.target = {"0.5 g/L", 46.5, "m.csv"};
  with.modulus_ratio = 0.33, with.simulated_modulus = 5e6, with.measured_modulus = 5.5e6;
  with.residual_strain = 0.21, with.measured_residual_strain = 0.3;
  with.cost = CostTerms{1e4, 2e4};
  with.measured_area = 3e5;
  without.target = {"x", 50.0, ""};
  const std::string md = prediction_report(c, {with, without});
  CHECK(md.find("| 0.5 g/L | 46.5 | 0.3300 | 5 | 5.5 | 0.2100 | 0.3000 | 0.03 | 0.100 |") != std::string::npos);
  CHECK(md.find("| x | 50 | 1.0000 | 0 |  | 0.0000 |  |  |  |") != std::string::npos);
  CHECK(md.find("Eq. 1 (given): ln E = -11.2500 + 3.1100 ln rho") != std::string::npos);
  CHECK(file_stem("0.5 g/L") == "0_5_g_L");
}

TEST_CASE("profile: every parameter times (1 + step), the optimum evaluated once, bad steps refused first",
          "[profile]") {
  ModelSpec optimum;
  optimum.bond_law = AerogelLaw{0.04, -0.5, 40.0};
  int calls = 0;
  const ModelCost cost = [&](const ModelSpec& m) {
    ++calls;
    const AerogelLaw& law = std::get<AerogelLaw>(m.bond_law);
    return CostTerms{std::abs(law.eps_y - 0.04), std::abs(law.alpha - 40.0)};
  };
  const auto points = cost_profile(optimum, {0, 2}, {-0.1, 0.0, 0.1}, cost);
  REQUIRE(points.size() == 6);
  CHECK(calls == 5);
  CHECK(points[0].parameter == "yield_strain");
  CHECK(points[0].value == Approx(0.036));
  CHECK(points[0].cost.load == Approx(0.004));
  CHECK(points[4].parameter == "interlocking_ratio");
  CHECK(points[4].cost.total() == 0.0);
  CHECK(points[5].value == Approx(44.0));
  const std::string csv = profile_csv(points, 2.0, "fitted.toml");
  CHECK(csv.find("interlocking_ratio,0.100,44,4e-06,0,4e-06,2\n") != std::string::npos);

  calls = 0;
  CHECK_THROWS_WITH(cost_profile(optimum, {0, 1}, {0.1, -3.0}, cost),
                    Catch::Contains("--steps") && Catch::Contains("yield_strain"));
  CHECK(calls == 0);
}

TEST_CASE("study: the child configs are the base config with the setting's values, as TOML", "[study]") {
  const StudyConfig c = read_study_config(kSource + "/tests/data/study_small.toml", "out");
  REQUIRE(c.settings.size() == 4);
  CHECK(c.settings[0].name() == "n600_v8000_s0.8_k1");  // the reference first
  CHECK(c.settings[1].name() == "n500_v8000_s0.8_k1");  // then the baseline
  StudySetting s = c.baseline;
  s.specimens = 3, s.loading_only = true, s.speed_mm_s = 1234.5, s.time_step_safety = 0.4;
  const ConfigTable child = ConfigTable::parse(setting_compression_config(c, s, "/tmp/x/specimen.toml"), "child");
  CHECK(child.table("specimen").string("config") == "/tmp/x/specimen.toml");
  CHECK(child.table("specimen").numbers("seeds") == std::vector<double>{1, 2, 3});
  CHECK(child.table("compression").number("punch_speed_mm_s") == 1234.5);
  CHECK(!child.table("compression").boolean("unload", true));
  CHECK(child.table("solver").number("time_step_safety") == 0.4);
  CHECK(!child.has("output"));
  CHECK(child.table("compression").number("max_strain") == 0.4);  // the base config's own keys stay
  const ConfigTable specimen = ConfigTable::parse(setting_specimen_config(c, s), "specimen");
  CHECK(specimen.table("coarse_graining").integer("target_particles") == 500);
  CHECK(specimen.table("particles").number("radius_um") == 152.5);
}

TEST_CASE("study: settings and grid values are checked against the ranges of the keys they stand for", "[study]") {
  const fs::path d = scratch("study_ranges");
  const std::string head = "[study]\nbase = \"b.toml\"\nfull_scale_specimen = \"s.toml\"\n";
  write(d / "setting.toml", head + "[[study.extra]]\ntime_step_safety = 50.0\n");
  CHECK_THROWS_WITH(read_study_config((d / "setting.toml").string()),
                    Catch::Contains("setting.toml: [study.extra[0]] time_step_safety (line 5)") &&
                        Catch::Contains("outside the valid range [0.001, 10]"));
  write(d / "grid.toml", head + "speeds_mm_s = [8000.0, 0.0]\n");
  CHECK_THROWS_WITH(read_study_config((d / "grid.toml").string()),
                    Catch::Contains("grid.toml: [study] speeds_mm_s (line 4): value 0 is outside the valid range"));
  write(d / "count.toml", head + "[study.baseline]\nparticles = 1.5e3\n");
  CHECK_THROWS_WITH(read_study_config((d / "count.toml").string()),
                    Catch::Contains("[study.baseline] particles") && Catch::Contains("expected an integer"));
  fs::remove_all(d);
}

TEST_CASE("study.csv rows read back by the header's column names", "[study]") {
  const FinishedSettings done = parse_finished_settings("# comment\npeak_memory_MB,setting,wall_seconds\n"
                                                        "56.7,n500_v8000_s0.8_k1,12.34\n");
  REQUIRE(done.size() == 1);
  CHECK(done.at("n500_v8000_s0.8_k1").wall_seconds == 12.34);
  CHECK(done.at("n500_v8000_s0.8_k1").peak_memory_mb == 56.7);
  CHECK(parse_finished_settings("setting,particles\nn500_v8000_s0.8_k1,500\n").empty());  // no cost columns
  CHECK(parse_finished_settings("n500_v8000_s0.8_k1,500,8000,0.8,1,0,12.34,56.7,0.01,0.02\n").empty());  // no header
}

TEST_CASE("study.csv rows read back; comments, the header and torn rows are skipped", "[study]") {
  const std::string csv = "# aerobpm fidelity study\n"
                          "setting,particles,speed_mm_s,time_step_safety,specimens,loading_only,wall_seconds,"
                          "peak_memory_MB,relative_error,relative_error_load\n"
                          "n500_v8000_s0.8_k1,500,8000,0.8,1,0,12.34,56.7,0.01,0.02\n"
                          "n600_v8000_s0.8_k1,600,8000,0.8,1,0,1x,\n"
                          "n700_v8000_s0.8_k1,700,8000,0.8,1,0,abc,5.0,,\n";
  const FinishedSettings done = parse_finished_settings(csv);
  REQUIRE(done.size() == 1);
  CHECK(done.at("n500_v8000_s0.8_k1").wall_seconds == 12.34);
  CHECK(done.at("n500_v8000_s0.8_k1").peak_memory_mb == 56.7);
}

TEST_CASE("command-line values are checked against the declaration of the key they stand for", "[options]") {
  const std::string config = kSource + "/tests/data/compress_small.toml";
  CHECK(read_compression_job(config, {}, 500.0).spec.punch_speed == 0.5);
  CHECK_THROWS_WITH(read_compression_job(config, {}, -5.0),
                    Catch::Contains("--speed") && Catch::Contains("punch_speed_mm_s") && Catch::Contains("range"));
}
