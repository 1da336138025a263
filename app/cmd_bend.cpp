// aerobpm bend CONFIG: three-point bending of a horizontal cylinder (docs/model.md section 5), averaged over
// specimens (experiments/bending_job.hpp).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/bending_job.hpp"

namespace aerobpm::cli {

namespace {
struct BendOptions {
  std::string config;
  ExperimentOverrides overrides;
};
}  // namespace

void add_bend_command(CLI::App& app) {
  auto opt = std::make_shared<BendOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bend",
      "Three-point bending: a horizontal cylinder on two cylindrical supports a span apart, loaded at mid-span by a "
      "cylindrical punch moving down at constant speed (then optionally back). Records the punch force against its "
      "displacement, the force on each support and (with tensile breakage on) the broken bonds; averages over the "
      "specimens. Writes CSV, HDF5 + XDMF with the final states, supports.csv and a PNG.");
  cmd->add_option("CONFIG", opt->config, "bending config (TOML), e.g. configs/bending/alginate_5gL_cg20k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", opt->overrides.model_file, "TOML whose [model] table replaces the config's (e.g. fitted.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->overrides.output, "output folder (default: [output] directory of the config)");
  cmd->footer(experiment_keys_help("[bending]\n" + describe(bending_params())));
  cmd->callback([opt] {
    const BendingJobResult r = run_bending_job(read_bending_job(opt->config, opt->overrides), Ranks::world());
    spdlog::info("{} specimen(s) in {:.1f} s; wrote {}, {} (+ .xdmf), {} and {}", r.run.runs.size(),
                 r.run.wall_seconds, r.paths.csv, r.paths.h5, r.supports_csv, r.paths.png);
  });
}

}  // namespace aerobpm::cli
