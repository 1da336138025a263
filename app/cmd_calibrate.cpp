// aerobpm calibrate CONFIG: the two-step calibration of docs/model.md section 6 against a measured curve;
// resumable (calibrate/calibration_job.hpp).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "calibrate/calibration_job.hpp"
#include "experiments/compression_config.hpp"

namespace aerobpm::cli {

namespace {
struct CalibrateOptions {
  std::string config;
  CalibrationOverrides overrides;
};

void print_result(const CalibrationJobResult& out) {
  const CalibrationResult& r = out.result;
  std::string fitted;
  for (std::size_t k = 0; k < r.names.size(); ++k) fitted += fmt::format(" {} = {:.6g}", r.names[k], r.fitted[k]);
  spdlog::info("fitted:{}; E_b = {:.6g} MPa; cost {:.5g} MPa ({:.2f} % of the area under the measured curve), from "
               "{:.5g} MPa at the start; {} evaluations ({} from the log), {}; {:.0f} s",
               fitted, r.model.bond_youngs * 1e-6, r.best_cost.total() * 1e-6,
               100.0 * r.best_cost.total() / r.measured_area, r.start_cost.total() * 1e-6, r.evaluations, r.replayed,
               r.stop_reason, r.wall_seconds);
  spdlog::info("wrote {}, {}, {} and the figures", out.files.fitted_toml, out.files.history_csv, out.files.report_md);
}
}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opt = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the model to a measured load/unload curve (docs/model.md section 6). Step 1 scales the bond and "
      "particle moduli until the simulated Young's modulus matches the measured one (short elastic runs); step 2 "
      "runs NLopt's Nelder-Mead simplex over the bond law parameters, minimising the paper's Eq. 3 cost of the "
      "full curve averaged over the configured specimens. Every evaluation is appended to <output>/log.csv as it "
      "finishes: the same command after an interruption resumes without repeating finished evaluations.");
  cmd->add_option("CONFIG", opt->config, "calibration config (TOML), e.g. configs/calibration/alginate_5gL_cg1k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->overrides.output, "output folder (default: [output] directory of the config)");
  cmd->add_flag("--restart", opt->overrides.restart, "discard the evaluation log and start from scratch");
  cmd->add_option("--start", opt->overrides.start_model,
                  "start from this model (e.g. the fitted.toml of a calibration on a coarser specimen) instead of "
                  "the config's [model]: the multi-fidelity route of docs/fidelity.md")
      ->check(CLI::ExistingFile);
  cmd->add_option("--initial-step", opt->overrides.initial_step,
                  "initial simplex: each coordinate x (1 + this); e.g. 0.02 when starting from a coarse fit "
                  "([calibration] initial_step, same range)");
  cmd->footer(experiment_keys_help(describe_calibration_keys() + "\n[compression]\n" + describe(compression_params())));
  cmd->callback([opt] {
    print_result(run_calibration_job(read_calibration_job(opt->config, opt->overrides), Ranks::world()));
  });
}

}  // namespace aerobpm::cli
