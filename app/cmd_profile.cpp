// aerobpm profile CONFIG --model fitted.toml: the cost profile around a calibrated optimum
// (calibrate/profile.hpp, docs/identifiability.md).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>

#include "app/commands.hpp"
#include "calibrate/profile.hpp"

namespace aerobpm::cli {

namespace {
struct ProfileOptions {
  std::string config;
  ExperimentOverrides overrides;
  std::vector<double> steps = default_profile_steps();
};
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
  cmd->add_option("--model", opt->overrides.model_file, "the calibrated model (fitted.toml); default: the config's [model]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--steps", opt->steps, "relative steps (default -0.3 -0.2 -0.1 -0.05 0 0.05 0.1 0.2 0.3)");
  cmd->add_option("-o,--output", opt->overrides.output, "output folder (default: [output] directory of the config)");
  cmd->callback([opt] {
    const ProfileJobResult r =
        run_profile_job(read_profile_job(opt->config, opt->overrides, opt->steps), Ranks::world());
    spdlog::info("wrote {} and {}", r.csv, r.png);
  });
}

}  // namespace aerobpm::cli
