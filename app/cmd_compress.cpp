// aerobpm compress CONFIG: the load/unload compression of docs/model.md section 5 on K specimens, averaged
// (experiments/compression_job.hpp).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/compression_job.hpp"

namespace aerobpm::cli {

namespace {
struct CompressOptions {
  std::string config;
  ExperimentOverrides overrides;
  std::optional<double> speed_mm_s;
};
}  // namespace

void add_compress_command(CLI::App& app) {
  auto opt = std::make_shared<CompressOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compress",
      "Uniaxial load/unload compression: the specimen stands on a fixed platform, a flat punch moves down at "
      "constant speed to max_strain and back up until its force stays zero. Stress = punch force / initial "
      "cross-section, strain = punch travel / initial height, both branches averaged over each interval of a "
      "fixed strain grid, then over the specimens (mean and standard deviation).");
  cmd->add_option("CONFIG", opt->config, "experiment config (TOML), e.g. configs/compression/alginate_5gL_cg1k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", opt->overrides.model_file,
                  "TOML whose [model] table replaces the config's (e.g. the fitted parameters of `calibrate`)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->overrides.output, "output folder (default: [output] directory of the config)");
  cmd->add_option("--speed", opt->speed_mm_s, "punch speed in mm/s (overrides [compression] punch_speed_mm_s)");
  cmd->footer(experiment_keys_help("[compression]\n" + describe(compression_params())));
  cmd->callback([opt] {
    const CompressionJob job = read_compression_job(opt->config, opt->overrides, opt->speed_mm_s);
    const CompressionJobResult r = run_compression_job(job, Ranks::world());
    spdlog::info("wrote {}, {} (+ .xdmf) and {}", r.paths.csv, r.paths.h5, r.paths.png);
  });
}

}  // namespace aerobpm::cli
