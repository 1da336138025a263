// The pieces the experiment commands share: child processes without a shell, the model-file rule, the [output]
// table, and the support-force table of bending.
#include <catch2/catch.hpp>
#include <spdlog/spdlog.h>

#include "tests/same_bits.hpp"
#include "tests/scratch.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "experiments/bending_job.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/model_file.hpp"
#include "experiments/outputs.hpp"
#include "experiments/subprocess.hpp"
#include "experiments/warnings.hpp"
#include "io/hdf5_file.hpp"

using namespace aerobpm;
using namespace aerobpm::testing;
namespace fs = std::filesystem;


TEST_CASE("a child process gets its arguments verbatim: spaces, quotes and $ are not interpreted", "[process]") {
  const fs::path d = scratch("process");
  const std::vector<std::string> args = {"a b", "it's", "$HOME", "x\"y", "--title", "5 g/L; rm -rf x"};
  std::vector<std::string> argv = {"/usr/bin/printf", "%s|"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_process(argv, (d / "out.log").string());
  CHECK(r.ok());
  CHECK(read(d / "out.log") == "a b|it's|$HOME|x\"y|--title|5 g/L; rm -rf x|");
  CHECK(r.peak_memory_mb > 0.0);
  CHECK(run_process({"/bin/false"}).exit_code == 1);
  CHECK(run_process({(d / "no_such_program").string()}).exit_code == -1);
  fs::remove_all(d);
}

TEST_CASE("a model file replaces exactly the material; the experiment keeps effects, break strain and solver",
          "[model]") {
  const fs::path d = scratch("model_file");
  ModelSpec experiment;  // every part away from its default, and from the file's
  experiment.bond_law = LinearElasticLaw{};
  experiment.bond_youngs = 5e6, experiment.particle_youngs_ratio = 2.0, experiment.poisson = 0.1;
  experiment.particle_density = 90.0;
  experiment.contact.sliding_friction = 0.3, experiment.contact.restitution = 0.9;
  experiment.contact.damping = hertz_damping_for_restitution(0.9);
  experiment.effects.damping = false, experiment.effects.gravity = true, experiment.effects.tensile_breakage = true;
  experiment.break_strain = 0.2;
  experiment.solver.time_step_safety = 0.4, experiment.solver.time_step_interval = 50;
  ModelSpec fitted;
  fitted.bond_law = AerogelLaw{0.041, -0.55, 44.0};
  fitted.bond_youngs = 17.25e6, fitted.particle_youngs_ratio = 0.3, fitted.poisson = 0.25;
  fitted.particle_density = 150.0;
  fitted.contact.rolling_friction = 0.02, fitted.contact.restitution = 0.7;
  fitted.contact.damping = hertz_damping_for_restitution(0.7);
  // A scene key in the file is read (it is declared) but not taken.
  std::string text = model_toml(fitted);
  text.replace(0, std::string("[model]\n").size(), "[model]\nbreak_strain = 0.9\n");
  write(d / "fitted.toml", text + "\n[fit]\ncost_MPa = 1.0\n");
  const ModelSpec m = with_model_file(experiment, (d / "fitted.toml").string());

  check_same_material(m, fitted);
  check_same_scene(m, experiment);

  write(d / "no_model.toml", "[fit]\ncost_MPa = 1.0\n");
  CHECK_THROWS_WITH(with_model_file(experiment, (d / "no_model.toml").string()),
                    Catch::Contains("no_model.toml") && Catch::Contains("no [model] table"));
  write(d / "typo.toml", "[model]\nbond_youngs_modulus_MPa = 10.0\nbond_youngs_modulus = 3\n");
  CHECK_THROWS_WITH(with_model_file(experiment, (d / "typo.toml").string()), Catch::Contains("unknown key"));
  fs::remove_all(d);
}

TEST_CASE("a [solver] key nobody declares is refused with the file, the table and the key", "[model]") {
  // The key of a row-sum time-step bound, which the kernel does not have (docs/performance.md, "Tried and dropped").
  const ConfigTable root =
      ConfigTable::parse("[solver]\ntime_step_safety = 0.5\ntime_step_power_steps = 1\n", "s.toml");
  (void)read_model(root);
  CHECK_THROWS_WITH(root.finish(), Catch::Contains("s.toml: [solver] time_step_power_steps (line 3): unknown key"));
}

TEST_CASE("[output]: -o wins over directory, which defaults to results/<config name>", "[output]") {
  const ConfigTable none = ConfigTable::parse("", "run.toml");
  CHECK(read_output_spec(none, ".", "configs/x/run.toml", "").directory == "results/run");
  const ConfigTable given = ConfigTable::parse("[output]\ndirectory = \"here\"\n", "run.toml");
  CHECK(read_output_spec(given, ".", "run.toml", "").directory == "here");
  CHECK(read_output_spec(given, ".", "run.toml", "there").directory == "there");
  const ConfigTable missing = ConfigTable::parse("[output]\nmeasured_curve = \"nope.csv\"\n", "run.toml");
  CHECK_THROWS_WITH(read_output_spec(missing, ".", "run.toml", ""),
                    Catch::Contains("measured_curve") && Catch::Contains("does not exist"));
}

TEST_CASE("supports.csv is the mean over the specimens, over the displacements every run reached", "[bending]") {
  BendingEnsemble e;
  e.runs.resize(2);
  for (int k = 0; k < 2; ++k) {
    BendingRun& r = e.runs[k];
    const std::size_t n = k == 0 ? 3 : 2;  // the second run is one grid point shorter
    for (std::size_t i = 0; i < n; ++i) {
      const double x = 1e-5 * double(i + 1), s = double(k + 1);
      r.curve.load.strain.push_back(x), r.curve.load.stress.push_back(10.0 * s);
      r.support_a.strain.push_back(x), r.support_a.stress.push_back(4.0 * s);
      r.support_b.strain.push_back(x), r.support_b.stress.push_back(6.0 * s);
      r.broken.strain.push_back(x), r.broken.stress.push_back(double(k));
    }
  }
  const std::string csv = support_forces_csv(e);
  CHECK(csv.find("displacement_mm,punch_force_N,support_a_N,support_b_N,broken_bonds\n") != std::string::npos);
  CHECK(csv.find("\n0.01,15,6,9,0.5\n0.02,15,6,9,0.5\n") != std::string::npos);
  CHECK(csv.find("0.03,") == std::string::npos);
}

TEST_CASE("a job's warnings are kept for its report, its info lines are not", "[report]") {
  std::vector<std::string> kept;
  {
    const WarningRecorder recorder;
    spdlog::info("progress");
    spdlog::warn("punch fast: {}", 2);
    spdlog::error("failed");
    kept = recorder.messages();
  }
  spdlog::warn("after the job");  // the recorder is gone
  CHECK(kept == std::vector<std::string>{"punch fast: 2", "failed"});
  CHECK(warnings_markdown(kept) == "## Warnings\n\n- punch fast: 2\n- failed\n\n");
  CHECK(warnings_markdown({}).empty());
}

TEST_CASE("the final-state XDMF points every data item at a dataset of its HDF5 file", "[output]") {
  const fs::path d = scratch("xdmf_final_state");
  FinalState s;
  s.position = {Vec3(0, 0, 0), Vec3(1e-3, 0, 0), Vec3(0, 1e-3, 0)};
  s.radius = {5e-4, 5e-4, 5e-4};
  s.bond_first = {0, 1};
  s.bond_second = {1, 2};
  s.bond_status = {0, 1};
  s.bond_strain = {0.0, -0.1};
  Curve c;
  c.load.strain = {0.0, 0.1};
  c.load.stress = {0.0, 1.0};
  c.load.stress_std = {0.0, 0.0};
  const ResultPaths p = write_results(d.string(), "compression", c, {c}, {s}, {"compression", "", {1}, {}});
  std::ifstream in(p.xdmf);
  std::stringstream text;
  text << in.rdbuf();
  const h5::File h5 = h5::File::open(p.h5);
  const std::regex item("Format=\"HDF\">compression\\.h5:([^<]*)</DataItem>");
  int items = 0;
  const std::string xml = text.str();
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    const std::string dataset = (*it)[1];
    INFO(dataset);
    CHECK(!dataset.empty());
    CHECK(h5.exists(dataset));
  }
  CHECK(items == 7);  // particles: vertex index, position, radius; bonds: pairs, position, status, strain
  fs::remove_all(d);
}
