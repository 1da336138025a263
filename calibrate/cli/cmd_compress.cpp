// aerobpm compress CONFIG: the load/unload compression of MODEL.md section 5 on K specimens, averaged; writes
// the curve (CSV, HDF5 + XDMF with the final states, PNG) and logs a summary of every run.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "calibrate/cli/commands.hpp"
#include "calibrate/cli/common.hpp"
#include "experiments/compression.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/outputs.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm::cli {

namespace {
struct CompressOptions {
  std::string config, model_file, output;
  std::optional<double> speed_mm_s;
};

void run(const CompressOptions& o) {
  const ConfigTable root = ConfigTable::load(o.config);
  const std::string base = folder_of(o.config);
  const SpecimenSource source = read_specimen_source(root, base);
  ModelSpec model = read_model_with_override(root, o.model_file);
  CompressionSpec spec = read_compression_spec(root);
  if (o.speed_mm_s) spec.punch_speed = *o.speed_mm_s * 1e-3;
  const OutputSpec out = read_output_spec(root, base, o.config, o.output);
  root.finish();

  log_model(model);
  spdlog::info("compression to strain {} at {} mm/s, grid {}", spec.max_strain, spec.punch_speed * 1e3,
               spec.strain_spacing);
  const std::vector<Specimen> specimens = generate_logged(source);
  Progress progress("compress", specimens.size());
  const EnsembleRun result = run_compression_ensemble(specimens, model, spec, progress);
  progress.finish();

  RunRecord record{"compression", root.text(), source.seeds, {}};
  std::vector<Curve> curves;
  std::vector<FinalState> states;
  for (const auto& r : result.runs) {
    record.summaries.push_back(summary_fields(r.summary));
    curves.push_back(r.curve);
    states.push_back(r.final_state);
    log_summary(r.summary);
  }
  spdlog::info("{} specimen(s) in {:.1f} s wall time ({})", result.runs.size(), result.wall_seconds,
               result.parallel_specimens ? "specimens in parallel, one thread each" : "threads inside each run");
  const ResultPaths paths = write_results(out.directory, "compression", result.mean, curves, states, record);
  std::vector<std::pair<std::string, std::string>> series = {{"simulated (mean of specimens)", paths.csv}};
  if (!out.measured_curve.empty()) series.insert(series.begin(), {"measured", out.measured_curve});
  plot_curves(paths.png, series, fmt::format("uniaxial compression, {}", std::filesystem::path(o.config).stem().string()));
  spdlog::info("wrote {}, {} (+ .xdmf) and {}", paths.csv, paths.h5, paths.png);
}
}  // namespace

void add_compress_command(CLI::App& app) {
  auto opt = std::make_shared<CompressOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compress",
      "Uniaxial load/unload compression: the specimen stands on a fixed platform, a flat punch moves down at "
      "constant speed to max_strain and back up until its force stays zero. Stress = punch force / initial "
      "cross-section, strain = punch travel / initial height, both branches averaged over each interval of a "
      "fixed strain grid, then over the specimens (mean and standard deviation).");
  cmd->add_option("CONFIG", opt->config, "experiment config (TOML), e.g. configs/compression/alginate_5gL_cg5k.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", opt->model_file,
                  "TOML whose [model] table replaces the config's (e.g. the fitted parameters of `calibrate`)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [output] directory of the config)");
  cmd->add_option("--speed", opt->speed_mm_s, "punch speed in mm/s (overrides [compression] punch_speed_mm_s)");
  cmd->footer(experiment_keys_help("[compression]\n" + describe(compression_params())));
  cmd->callback([opt] { run(*opt); });
}

}  // namespace aerobpm::cli
