// aerobpm calibrate CONFIG: the two-step calibration of MODEL.md section 6 against a measured curve; resumable.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "calibrate/calibration_config.hpp"
#include "calibrate/report.hpp"
#include "calibrate/cli/commands.hpp"
#include "calibrate/cli/common.hpp"
#include "experiments/compression_config.hpp"

namespace aerobpm::cli {

namespace {
struct CalibrateOptions {
  std::string config, output, start;
  double initial_step = 0.0;  // 0: the config's
  bool restart = false;
};

std::string file_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void run(const CalibrateOptions& o) {
  const ConfigTable root = ConfigTable::load(o.config);
  const std::string base = folder_of(o.config);
  const SpecimenSource source = read_specimen_source(root, base);
  CalibrationProblem problem;
  problem.model = read_model_with_override(root, o.start);
  problem.compression = read_compression_spec(root);
  CalibrationConfig cal = read_calibration_config(root, problem.model.bond_law, base);
  if (o.initial_step > 0.0) cal.spec.initial_step = o.initial_step;
  const OutputSpec out = read_output_spec(root, base, o.config, o.output);
  root.finish();
  problem.measured = read_measured_curve(cal.measured_curve);

  // Everything that determines the costs goes into the log's fingerprint.
  const std::string fp =
      fingerprint(root.text() + file_text(cal.measured_curve) + source.config_text + AEROBPM_VERSION +
                  (o.start.empty() ? "" : file_text(o.start)) + fmt::format("{}", cal.spec.initial_step));
  const std::string log_path = (std::filesystem::path(out.directory) / "log.csv").string();
  if (o.restart) std::filesystem::remove(log_path);
  std::vector<std::string> columns = log_columns(problem.model.bond_law, cal.spec);
  EvaluationLog log(log_path, fp, columns);
  if (!log.entries().empty())
    spdlog::info("resuming from {} ({} finished evaluations)", log_path, log.entries().size());

  log_model(problem.model);
  problem.specimens = generate_logged(source);
  spdlog::info("calibrating against {} with {} specimen(s); punch {} mm/s; simplex over {} parameter(s)",
               cal.measured_curve, problem.specimens.size(), problem.compression.punch_speed * 1e3, columns.size() - 1);
  const CalibrationResult r = calibrate(problem, cal.spec, log);
  const CalibrationOutputs files =
      write_calibration_outputs(out.directory, r, problem, log, o.config, root.text(), source.seeds);
  std::string fitted;
  for (std::size_t k = 0; k < r.names.size(); ++k) fitted += fmt::format(" {} = {:.6g}", r.names[k], r.fitted[k]);
  spdlog::info("fitted:{}; E_b = {:.6g} MPa; cost {:.5g} MPa ({:.2f} % of the area under the measured curve), from "
               "{:.5g} MPa at the start; {} evaluations ({} from the log), {}; {:.0f} s",
               fitted, r.model.bond_youngs * 1e-6, r.best_cost.total() * 1e-6,
               100.0 * r.best_cost.total() / r.measured_area, r.start_cost.total() * 1e-6, r.evaluations, r.replayed,
               r.stop_reason, r.wall_seconds);
  spdlog::info("wrote {}, {}, {} and the figures", files.fitted_toml, files.history_csv, files.report_md);
}
}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the model to a measured load/unload curve (MODEL.md section 6). Step 1 scales the bond and particle "
      "moduli until the simulated Young's modulus matches the measured one (short elastic runs); step 2 runs "
      "NLopt's Nelder-Mead simplex over the bond law parameters, minimising the paper's Eq. 3 cost of the full "
      "curve averaged over the configured specimens. Every evaluation is appended to <output>/log.csv as it "
      "finishes: the same command after an interruption resumes without repeating finished evaluations.");
  cmd->add_option("CONFIG", opt->config, "calibration config (TOML), e.g. configs/calibration/alginate_5gL_cg1k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [output] directory of the config)");
  cmd->add_flag("--restart", opt->restart, "discard the evaluation log and start from scratch");
  cmd->add_option("--start", opt->start,
                  "start from this model (e.g. the fitted.toml of a calibration on a coarser specimen) instead of "
                  "the config's [model]: the multi-fidelity route of docs/fidelity.md")
      ->check(CLI::ExistingFile);
  cmd->add_option("--initial-step", opt->initial_step,
                  "initial simplex: each coordinate x (1 + this); e.g. 0.02 when starting from a coarse fit")
      ->check(CLI::Range(1e-6, 10.0));
  cmd->footer(experiment_keys_help(describe_calibration_keys() + "\n[compression]\n" + describe(compression_params())));
  cmd->callback([opt] { run(*opt); });
}

}  // namespace aerobpm::cli
