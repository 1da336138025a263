// aerobpm predict CONFIG: fit the Eq. 1 power law E(rho), then predict the compression curves of other densities
// (crosslinking degrees) from a calibrated model (calibrate/prediction_job.hpp).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/common.hpp"
#include "calibrate/prediction_job.hpp"
#include "experiments/compression_config.hpp"

namespace aerobpm::cli {

namespace {
struct PredictOptions {
  std::string config;
  ExperimentOverrides overrides;
  std::optional<std::string> band_samples;  // checked as the key's value by read_prediction_job
};
}  // namespace

void add_predict_command(CLI::App& app) {
  auto opt = std::make_shared<PredictOptions>();
  CLI::App* cmd = app.add_subcommand(
      "predict",
      "Predict other crosslinking degrees: fit the paper's Eq. 1 (ln E = a + b ln rho) to (density, modulus) data "
      "(or take a and b as given), scale the calibrated model's bond and particle moduli by E(rho)/E(rho_ref) for "
      "each target density, keep the bond law parameters, run the compression, and report the Eq. 3 distance to "
      "the target's measured curve when one is given. Writes each curve, one figure with all of them, and "
      "prediction.md.");
  cmd->add_option("CONFIG", opt->config, "prediction config (TOML), e.g. configs/prediction/alginate_cg1k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", opt->overrides.model_file, "calibrated model (fitted.toml), instead of [prediction] model")
      ->check(CLI::ExistingFile);
  cmd->add_option("--band-samples", opt->band_samples,
                  "prediction bands from this many posterior samples per target (overrides [prediction] band_samples; "
                  "0: none)");
  cmd->add_option("-o,--output", opt->overrides.output, "output folder (default: [output] directory of the config)");
  cmd->footer(
      experiment_keys_help(describe_prediction_keys() + "\n[compression]\n" + describe(compression_params())));
  cmd->callback([opt] {
    const PredictionJobResult r =
        run_prediction_job(read_prediction_job(opt->config, opt->overrides, opt->band_samples), Ranks::world());
    spdlog::info("wrote {} and {}", r.figure, r.report);
  });
}

}  // namespace aerobpm::cli
