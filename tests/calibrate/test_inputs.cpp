// Inputs that would run and give a meaningless answer are refused, naming the file, line or key.
#include <catch2/catch.hpp>

#include "tests/scratch.hpp"

#include <filesystem>
#include <fstream>

#include "calibrate/calibration_job.hpp"
#include "calibrate/evaluation_log.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/prediction_job.hpp"

using namespace aerobpm;
using namespace aerobpm::testing;
namespace fs = std::filesystem;

namespace {
const std::string kSource = AEROBPM_SOURCE_DIR;
const std::string kCurve = "strain,stress_MPa,branch\n0.0,0.0,load\n0.1,0.5,load\n0.1,0.5,unload\n0.05,0.0,unload\n";
}  // namespace

TEST_CASE("measured curves: a byte-order mark is skipped; huge, zero and impossible values are refused", "[curve]") {
  CHECK(parse_measured_curve("\xEF\xBB\xBF" + kCurve, "bom.csv").curve.load.size() == 2);
  std::string huge = kCurve;
  huge.replace(huge.find("0.5,load"), 3, "1e308");
  CHECK_THROWS_WITH(parse_measured_curve(huge, "huge.csv"), Catch::Contains("huge.csv:3") && Catch::Contains("1e308"));
  CHECK_THROWS_WITH(parse_measured_curve("strain,stress_MPa,branch\n0,0,load\n0.1,0,load\n0.1,0,unload\n0,0,unload\n",
                                         "zero.csv"),
                    Catch::Contains("zero.csv") && Catch::Contains("every stress of the loading branch is zero"));
  std::string beyond = kCurve;
  beyond.replace(beyond.find("0.1,0.5,load"), 3, "1.5");
  CHECK_THROWS_WITH(parse_measured_curve(beyond, "beyond.csv"), Catch::Contains("beyond.csv:3"));
}

TEST_CASE("an edited log row whose cost is not the sum of its parts is refused with its line", "[calibration]") {
  const fs::path d = scratch("edited_log");
  const std::string path = (d / "log.csv").string();
  {
    EvaluationLog log(path, "fp", {"a"});
    log.append({"simplex", 1, {0.5}, 3.0, 1.0, 2.0, 0.1});
    log.append({"simplex", 2, {0.6}, 5.0, 2.0, 3.0, 0.1});
  }
  CHECK(EvaluationLog(path, "fp", {"a"}).entries().size() == 2);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find(",2,3,0.100"), 10, ",2.5,3,0.100");  // row 4: cost_load changed by hand
  write(path, text);
  CHECK_THROWS_WITH(EvaluationLog(path, "fp", {"a"}), Catch::Contains("log.csv:4") && Catch::Contains("not the sum"));
  fs::remove_all(d);
}

TEST_CASE("calibration configs: a simulated test shorter than the curve and a tiny budget are refused",
          "[calibration]") {
  const fs::path d = scratch("calibration_inputs");
  const std::string base = "[specimen]\nconfig = \"" + kSource + "/configs/specimens/cg_300.toml\"\nseeds = [1]\n"
                           "[calibration]\nmeasured_curve = \"" + kSource + "/configs/curves/alginate_5gL.csv\"\n";
  write(d / "short.toml", base + "[compression]\nmax_strain = 0.2\n");
  CHECK_THROWS_WITH(read_calibration_job((d / "short.toml").string()),
                    Catch::Contains("short.toml") && Catch::Contains("max_strain") && Catch::Contains("below the largest strain"));
  write(d / "budget.toml", base + "max_evaluations = 4\n");
  CHECK_THROWS_WITH(read_calibration_job((d / "budget.toml").string()),
                    Catch::Contains("budget.toml") && Catch::Contains("max_evaluations") && Catch::Contains("at least 5"));
  write(d / "walls.toml", base + "[model.effects]\nwall_contacts = false\n");
  CHECK_THROWS_WITH(read_calibration_job((d / "walls.toml").string()),
                    Catch::Contains("walls.toml") && Catch::Contains("wall_contacts"));
  write(d / "seeds.toml", "[specimen]\nconfig = \"" + kSource + "/configs/specimens/cg_300.toml\"\nseeds = [1, 2, 1]\n");
  CHECK_THROWS_WITH(read_calibration_job((d / "seeds.toml").string()),
                    Catch::Contains("seeds") && Catch::Contains("listed twice"));
  fs::remove_all(d);
}

TEST_CASE("the stop criteria are not part of the log's fingerprint: raising the budget, the restarts or max_steps resumes", "[calibration]") {
  const fs::path d = scratch("fingerprint_budget");
  const std::string base = "[specimen]\nconfig = \"" + kSource + "/configs/specimens/cg_300.toml\"\nseeds = [1]\n"
                           "[calibration]\nmeasured_curve = \"" + kSource + "/configs/curves/alginate_5gL.csv\"\n";
  write(d / "a.toml", base + "max_evaluations = 20\nxtol_rel = 1e-3\n");
  write(d / "b.toml", base + "max_evaluations = 60\nftol_rel = 1e-5\nrestarts = 0\n");
  write(d / "c.toml", base + "max_evaluations = 20\ninitial_step = 0.1\n");
  write(d / "e.toml", base + "max_evaluations = 20\nxtol_rel = 1e-3\n[compression]\nmax_steps = 1e10\n");
  const std::string a = calibration_fingerprint(read_calibration_job((d / "a.toml").string()));
  CHECK(a == calibration_fingerprint(read_calibration_job((d / "b.toml").string())));
  CHECK(a != calibration_fingerprint(read_calibration_job((d / "c.toml").string())));
  CHECK(a == calibration_fingerprint(read_calibration_job((d / "e.toml").string())));  // max_steps: whether, not what
  fs::remove_all(d);
}

TEST_CASE("two prediction targets that would write the same files are refused", "[prediction]") {
  const fs::path d = scratch("predict_names");
  write(d / "fitted.toml", "[model]\nbond_youngs_modulus_MPa = 16.0\n");
  write(d / "p.toml", "[prediction]\nmodel = \"fitted.toml\"\nreference_density_kg_m3 = 66.3\n"
                      "[[prediction.target]]\nname = \"1 g/L\"\ndensity_kg_m3 = 40.0\n"
                      "[[prediction.target]]\nname = \"1 g_L\"\ndensity_kg_m3 = 50.0\n");
  CHECK_THROWS_WITH(read_prediction_config(ConfigTable::load((d / "p.toml").string()), d.string(), ""),
                    Catch::Contains("p.toml") && Catch::Contains("same files"));
  fs::remove_all(d);
}

TEST_CASE("a specimen file changed since the log began is refused naming it and resumes once restored",
          "[calibration]") {
  const fs::path d = scratch("specimen_changed");
  write(d / "c.toml", "[specimen]\nfiles = [\"calspec.h5\"]\n[calibration]\nmeasured_curve = \"" + kSource +
                          "/configs/curves/alginate_5gL.csv\"\n");
  const std::string config = (d / "c.toml").string(), log_path = (d / "log.csv").string();
  const auto open_log = [&] {
    const CalibrationJob job = read_calibration_job(config);
    return EvaluationLog(log_path, calibration_fingerprint(job), {"a"}, job.inputs);
  };
  write(d / "calspec.h5", "the first specimen");
  open_log().append({"simplex", 1, {0.5}, 3.0, 1.0, 2.0, 0.1});
  write(d / "calspec.h5", "another specimen");
  CHECK_THROWS_WITH(open_log(), Catch::Contains("log.csv: specimen " + (d / "calspec.h5").string() +
                                                " has changed since this calibration began") &&
                                    Catch::Contains("Restore the file, or remove " + log_path));
  write(d / "calspec.h5", "the first specimen");
  CHECK(open_log().entries().size() == 1);
  fs::remove_all(d);
}
