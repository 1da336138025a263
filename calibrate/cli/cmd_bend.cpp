// aerobpm bend CONFIG: three-point bending of a horizontal cylinder (MODEL.md section 5), averaged over specimens.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "calibrate/cli/commands.hpp"
#include "calibrate/cli/common.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm::cli {

namespace {
struct BendOptions {
  std::string config, model_file, output;
};

// Support forces and broken bonds over displacement, one file per specimen set (mean over specimens).
std::string supports_csv(const BendingEnsemble& e) {
  std::string s = "# three-point bending: mean over specimens of the upward force on each support and of the number "
                  "of broken bonds\ndisplacement_mm,punch_force_N,support_a_N,support_b_N,broken_bonds\n";
  const auto& ref = e.runs.front();
  std::size_t n = ref.curve.load.size();
  for (const auto& r : e.runs) n = std::min({n, r.curve.load.size(), r.support_a.size(), r.support_b.size(), r.broken.size()});
  const double k = double(e.runs.size());
  for (std::size_t i = 0; i < n; ++i) {
    double f = 0, a = 0, b = 0, nb = 0;
    for (const auto& r : e.runs)
      f += r.curve.load.stress[i] / k, a += r.support_a.stress[i] / k, b += r.support_b.stress[i] / k,
          nb += r.broken.stress[i] / k;
    s += fmt::format("{:.6g},{:.8g},{:.8g},{:.8g},{:.6g}\n", ref.curve.load.strain[i] * 1e3, f, a, b, nb);
  }
  return s;
}

void run(const BendOptions& o) {
  const ConfigTable root = ConfigTable::load(o.config);
  const std::string base = folder_of(o.config);
  const SpecimenSource source = read_specimen_source(root, base);
  const ModelSpec model = read_model_with_override(root, o.model_file);
  const BendingSpec spec = read_bending_spec(root);
  const OutputSpec out = read_output_spec(root, base, o.config, o.output);
  root.finish();
  log_model(model);
  spdlog::info("three-point bending: span {:.6g} mm, supports and punch {:.6g} / {:.6g} mm, punch {:.6g} mm/s to {:.6g} mm",
               spec.span * 1e3, 2e3 * spec.support_radius(), 2e3 * spec.punch_radius(), spec.punch_speed * 1e3,
               spec.max_displacement * 1e3);
  const std::vector<Specimen> specimens = generate_logged(source);
  Progress progress("bend", specimens.size());
  const BendingEnsemble result = run_bending_ensemble(specimens, model, spec, progress);
  progress.finish();
  RunRecord record{"three-point bending", root.text(), source.seeds, {}};
  std::vector<Curve> curves;
  std::vector<FinalState> states;
  for (const auto& r : result.runs) {
    record.summaries.push_back(summary_fields(r.summary));
    curves.push_back(r.curve), states.push_back(r.final_state);
    log_summary(r.summary);
    spdlog::info("  peak force {:.4g} N at {:.3f} mm; {} bonds broken", r.peak_force, r.peak_displacement * 1e3,
                 r.summary.bonds_broken);
  }
  const CurveColumns columns{"displacement_mm", "force_N", "force_std_N", 1e3, 1.0};
  const ResultPaths paths = write_results(out.directory, "bending", result.mean, curves, states, record, columns);
  write_text_file((std::filesystem::path(out.directory) / "supports.csv").string(), supports_csv(result));
  std::vector<std::pair<std::string, std::string>> series = {{"simulated (mean of specimens)", paths.csv}};
  if (!out.measured_curve.empty()) series.insert(series.begin(), {"measured", out.measured_curve});
  plot_curves(paths.png, series, "three-point bending", {"--xlabel", "punch displacement [mm]", "--ylabel", "force [N]"});
  spdlog::info("{} specimen(s) in {:.1f} s; wrote {}, {} (+ .xdmf), supports.csv and {}", result.runs.size(),
               result.wall_seconds, paths.csv, paths.h5, paths.png);
}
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
  cmd->add_option("--model", opt->model_file, "TOML whose [model] table replaces the config's (e.g. fitted.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [output] directory of the config)");
  cmd->footer(experiment_keys_help("[bending]\n" + describe(bending_params())));
  cmd->callback([opt] { run(*opt); });
}

}  // namespace aerobpm::cli
