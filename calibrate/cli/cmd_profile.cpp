// aerobpm profile CONFIG --model fitted.toml: the cost profile around a calibrated optimum (each fitted parameter
// from -30 % to +30 % with the others fixed): which parameters the curves determine well (docs/identifiability.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "calibrate/calibration_config.hpp"
#include "calibrate/cli/commands.hpp"
#include "calibrate/cli/common.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm::cli {

namespace {
struct ProfileOptions {
  std::string config, model, output;
  std::vector<double> steps = {-0.3, -0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.3};
};

void run(const ProfileOptions& o) {
  const ConfigTable root = ConfigTable::load(o.config);
  const std::string base = folder_of(o.config);
  const SpecimenSource source = read_specimen_source(root, base);
  const ModelSpec model = read_model_with_override(root, o.model);
  const CompressionSpec compression = read_compression_spec(root);
  const CalibrationConfig cal = read_calibration_config(root, model.bond_law, base);
  OutputSpec out = read_output_spec(root, base, o.config, o.output);
  root.finish();
  const MeasuredCurve measured = read_measured_curve(cal.measured_curve);
  const double area = curve_area(measured.curve);
  const std::vector<Specimen> specimens = generate_logged(source);
  log_model(model);

  std::string csv = fmt::format("# cost profile around {}: each parameter x (1 + step), the others fixed\n"
                                "parameter,step,value,cost_MPa,cost_load_MPa,cost_unload_MPa,relative_cost\n",
                                o.model.empty() ? o.config : o.model);
  const std::size_t total = cal.spec.fit.size() * o.steps.size();
  std::size_t done = 0;
  Progress progress("profile", 1);
  std::optional<CostTerms> at_optimum, latest;
  for (std::size_t k : cal.spec.fit) {
    for (double step : o.steps) {
      ModelSpec m = model;
      set_parameter(m.bond_law, k, parameter(m.bond_law, k) * (1.0 + step));
      // The optimum itself (step 0) is the same run for every parameter: run it once.
      const bool centre = step == 0.0;
      if (!centre || !at_optimum)
        (centre ? at_optimum : latest) =
            curve_distance(measured.curve, run_compression_ensemble(specimens, m, compression).mean, cal.spec.cost_grid);
      const CostTerms t = centre ? *at_optimum : *latest;
      const ParamSpec& spec = parameter_spec(m.bond_law, k);
      csv += fmt::format("{},{:.3f},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g}\n", spec.key, step,
                         parameter(m.bond_law, k) / spec.to_si, t.total() * 1e-6, t.load * 1e-6,
                         t.unload * 1e-6, t.total() / area);
      progress.update(0, double(++done) / double(total),
                      fmt::format("{} {:+.0f} %: cost {:.4g} MPa", spec.key, 100 * step, t.total() * 1e-6));
    }
  }
  progress.finish();
  std::filesystem::create_directories(out.directory);
  const std::string path = (std::filesystem::path(out.directory) / "profile.csv").string();
  write_text_file(path, csv);
  const std::string png = (std::filesystem::path(out.directory) / "profile.png").string();
  const std::string script = std::string(AEROBPM_SOURCE_DIR) + "/scripts/plot_profile.py";
  if (std::system(fmt::format("/usr/bin/python3 '{}' '{}' '{}' 2>&1", script, path, png).c_str()) != 0)
    spdlog::warn("no profile plot written");
  spdlog::info("wrote {} and {}", path, png);
}
}  // namespace

void add_profile_command(CLI::App& app) {
  auto opt = std::make_shared<ProfileOptions>();
  CLI::App* cmd = app.add_subcommand(
      "profile",
      "Cost profile around a calibrated optimum: every fitted bond law parameter is multiplied by (1 + step) for "
      "each step, the others kept, and the Eq. 3 cost against the calibration's measured curve recorded. Shows "
      "which parameters the curves determine well. Writes profile.csv and profile.png into the output folder.");
  cmd->add_option("CONFIG", opt->config, "the calibration config (specimens, compression, measured curve)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", opt->model, "the calibrated model (fitted.toml); default: the config's [model]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--steps", opt->steps, "relative steps (default -0.3 -0.2 -0.1 -0.05 0 0.05 0.1 0.2 0.3)");
  cmd->add_option("-o,--output", opt->output, "output folder (default: [output] directory of the config)");
  cmd->callback([opt] { run(*opt); });
}

}  // namespace aerobpm::cli
