// aerobpm predict CONFIG: fit the Eq. 1 power law E(rho), then predict the compression curves of other densities
// (crosslinking degrees) from a calibrated model by scaling its moduli; compare with measured curves if given.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "calibrate/measured_curve.hpp"
#include "calibrate/prediction.hpp"
#include "calibrate/cli/commands.hpp"
#include "calibrate/cli/common.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/outputs.hpp"

namespace aerobpm::cli {

namespace {
struct PredictOptions {
  std::string config, output, model;
};

struct PredictionConfig {
  std::string model_file;
  PowerLaw law;
  std::string power_law_data;  // empty: a and b given
  double reference_density = 0.0;
  double yield_stress_exponent = 0.0;  // stress-based yield only: sigma_y ~ (E ratio)^this
  std::vector<PredictionTarget> targets;
};

double density_from_curve(const std::string& path) {
  const auto d = read_measured_curve(path).number("density_kg_m3");
  return d ? *d : 0.0;
}

PredictionConfig read_prediction(const ConfigTable& root, const std::string& base, const std::string& model_override) {
  const ConfigTable t = root.table("prediction");
  PredictionConfig c;
  if (model_override.empty() && !t.has("model"))
    t.fail("model", "no calibrated model: give [prediction] model = \"fitted.toml\" or --model");
  c.model_file = model_override.empty() ? resolve_path(base, t.string("model")) : model_override;
  if (!model_override.empty() && t.has("model")) (void)t.string("model");  // --model wins
  if (!std::filesystem::exists(c.model_file))
    t.fail("model", fmt::format("calibrated model '{}' does not exist (run `aerobpm calibrate` first)", c.model_file));
  const ConfigTable law = t.table("power_law");
  if (law.has("data")) {
    c.power_law_data = resolve_path(base, law.string("data"));
    const DensityModulusData d = read_density_modulus(c.power_law_data);
    c.law = fit_power_law(d.density, d.modulus_MPa);
  } else {
    c.law.a = law.number("a", -11.25);
    c.law.b = law.number("b", 3.11);
  }
  if (t.has("reference_density_kg_m3")) {
    c.reference_density = t.number("reference_density_kg_m3");
  } else {  // the density in the header of the curve the model was calibrated on
    const ConfigTable fitted = ConfigTable::load(c.model_file);
    const ConfigTable fit = fitted.table("fit");
    if (fit.has("measured_curve")) c.reference_density = density_from_curve(fit.string("measured_curve"));
    if (!(c.reference_density > 0.0))
      t.fail("reference_density_kg_m3", "not given, and the calibrated model's curve has no density_kg_m3 header");
  }
  c.yield_stress_exponent = t.number("yield_stress_exponent", 0.0);
  for (const ConfigTable& g : t.tables("target")) {
    PredictionTarget p;
    p.name = g.string("name");
    if (g.has("measured_curve")) p.measured_curve = resolve_path(base, g.string("measured_curve"));
    p.density = g.has("density_kg_m3") ? g.number("density_kg_m3")
                                        : (p.measured_curve.empty() ? 0.0 : density_from_curve(p.measured_curve));
    if (!(p.density > 0.0)) g.fail("density_kg_m3", "give the density (or a measured curve with a density header)");
    c.targets.push_back(p);
  }
  if (c.targets.empty()) t.fail("target", "no [[prediction.target]] tables: nothing to predict");
  return c;
}

std::string slug(const std::string& name) {
  std::string s;
  for (char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return s;
}

void run(const PredictOptions& o) {
  const ConfigTable root = ConfigTable::load(o.config);
  const std::string base = folder_of(o.config);
  const SpecimenSource source = read_specimen_source(root, base);
  const CompressionSpec compression = read_compression_spec(root);
  const PredictionConfig pc = read_prediction(root, base, o.model);
  const OutputSpec out = read_output_spec(root, base, o.config, o.output);
  ModelSpec model = read_model(root);
  root.finish();
  model = read_model_with_override(root, pc.model_file);

  if (pc.power_law_data.empty())
    spdlog::info("Eq. 1: ln E = {:.4f} + {:.4f} ln rho (given)", pc.law.a, pc.law.b);
  else
    spdlog::info("Eq. 1 fitted to {} points of {}: ln E = {:.4f} (+- {:.4f}) + {:.4f} (+- {:.4f}) ln rho, R^2 = {:.4f}",
                 pc.law.points, pc.power_law_data, pc.law.a, pc.law.se_a, pc.law.b, pc.law.se_b, pc.law.r2);
  spdlog::info("calibrated at rho_ref = {:.4g} kg/m^3", pc.reference_density);
  log_model(model);
  const std::vector<Specimen> specimens = generate_logged(source);

  std::vector<std::pair<std::string, std::string>> series;
  std::string table = "| target | density (kg/m^3) | E / E_ref | E predicted (MPa) | E measured (MPa) | residual strain "
                      "predicted | residual strain measured | Eq. 3 distance (MPa) | / area |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& target : pc.targets) {
    Progress progress("predict " + target.name, specimens.size());
    const PredictionItem item = predict_one(specimens, model, pc.law, pc.reference_density, target, compression, progress,
                                                pc.yield_stress_exponent);
    progress.finish();
    RunRecord record{"prediction " + target.name, root.text(), source.seeds, {}};
    std::vector<Curve> curves;
    std::vector<FinalState> states;
    for (const auto& r : item.run.runs) {
      curves.push_back(r.curve), states.push_back(r.final_state);
      record.summaries.push_back(summary_fields(r.summary));
    }
    const ResultPaths paths = write_results(out.directory, "predicted_" + slug(target.name), item.run.mean, curves,
                                            states, record);
    std::string measured_residual = "", distance = "", rel = "", e_meas = "";
    if (!target.measured_curve.empty()) {
      series.push_back({"measured " + target.name, target.measured_curve});
      const MeasuredCurve m = read_measured_curve(target.measured_curve);
      measured_residual = fmt::format("{:.4f}", m.curve.unload.strain.back());
      distance = fmt::format("{:.4g}", item.cost->total() * 1e-6);
      rel = fmt::format("{:.3f}", item.cost->total() / item.measured_area);
      e_meas = fmt::format("{:.4g}", item.measured_modulus * 1e-6);
    }
    series.push_back({"predicted " + target.name, paths.csv});
    table += fmt::format("| {} | {:.4g} | {:.4f} | {:.4g} | {} | {:.4f} | {} | {} | {} |\n", target.name,
                         target.density, item.modulus_ratio, item.simulated_modulus * 1e-6, e_meas,
                         item.residual_strain, measured_residual, distance, rel);
    spdlog::info("{}: rho = {:.4g} kg/m^3, E ratio {:.4f}, predicted E = {:.4g} MPa, residual strain {:.4f}{}", target.name,
                 target.density, item.modulus_ratio, item.simulated_modulus * 1e-6, item.residual_strain,
                 distance.empty() ? "" : fmt::format(", Eq. 3 distance to the measured curve {} MPa ({} of its area)",
                                                     distance, rel));
  }
  const std::string png = (std::filesystem::path(out.directory) / "prediction.png").string();
  plot_curves(png, series, "prediction across crosslinking degrees (Eq. 1)");
  std::string md = fmt::format(
      "# Prediction across densities\n\nModel `{}` calibrated at rho_ref = {:.4g} kg/m^3; moduli scaled by "
      "E(rho)/E(rho_ref), bond law parameters unchanged.\n\n",
      pc.model_file, pc.reference_density);
  if (pc.power_law_data.empty())
    md += fmt::format("Eq. 1 (given): ln E = {:.4f} + {:.4f} ln rho.\n\n", pc.law.a, pc.law.b);
  else
    md += fmt::format("Eq. 1 fitted to {} points (`{}`): ln E = **{:.4f}** (+- {:.4f}) + **{:.4f}** (+- {:.4f}) ln rho, "
                      "R^2 = {:.4f} (E in MPa, rho in kg/m^3; the paper: -11.25 + 3.11 ln rho).\n\n",
                      pc.law.points, pc.power_law_data, pc.law.a, pc.law.se_a, pc.law.b, pc.law.se_b, pc.law.r2);
  md += table + "\n![measured and predicted curves](prediction.png)\n";
  write_text_file((std::filesystem::path(out.directory) / "prediction.md").string(), md);
  spdlog::info("wrote {} and {}/prediction.md", png, out.directory);
}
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
  cmd->add_option("--model", opt->model, "calibrated model (fitted.toml), instead of [prediction] model")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [output] directory of the config)");
  cmd->footer(experiment_keys_help(
      "[prediction] model = \"fitted.toml\", reference_density_kg_m3 (default: from the calibration curve's "
      "header), yield_stress_exponent (aerogel_stress_yield only: sigma_y x (E ratio)^this; default 0)\n[prediction.power_law] data = \"modulus_vs_density.csv\" (fit) or a, b\n[[prediction.target]] name, "
      "density_kg_m3 (default: from its curve's header), measured_curve\n\n[compression]\n" +
      describe(compression_params())));
  cmd->callback([opt] { run(*opt); });
}

}  // namespace aerobpm::cli
