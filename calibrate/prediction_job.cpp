#include "calibrate/prediction_job.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "calibrate/measured_curve.hpp"
#include "calibrate/power_law_config.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/model_file.hpp"
#include "experiments/run_log.hpp"
#include "experiments/warnings.hpp"
#include "io/folder_lock.hpp"

namespace aerobpm {

namespace {
namespace fs = std::filesystem;

constexpr ParamSpec kDensity{"density_kg_m3", 1.0, kAerogelDensity.min, kAerogelDensity.max,
                             "aerogel density of the target", "from its curve's header"};
constexpr ParamSpec kReferenceDensity{"reference_density_kg_m3", 1.0, kAerogelDensity.min, kAerogelDensity.max,
                                      "aerogel density the model was calibrated at",
                                      "from the header of the calibration's curve"};
constexpr ParamSpec kBandSamples{"band_samples", 1.0, 0, 10000,
                                 "prediction bands: run this many samples of the calibration's posterior "
                                 "(posterior.csv beside the model) per target"};
constexpr std::array<Field<PredictionConfig>, 3> kPrediction{{
    {kReferenceDensity, &PredictionConfig::reference_density},
    {kBandSamples, &PredictionConfig::band_samples},
    {{"yield_stress_exponent", 1.0, -10.0, 10.0, "aerogel_stress_yield only: sigma_y scales with (E / E_ref)^this"},
     &PredictionConfig::yield_stress_exponent},
}};
constexpr std::array<Field<PredictionTarget>, 1> kTarget{{{kDensity, &PredictionTarget::density}}};

// The keys that are not single numbers.
constexpr KeyDoc kModel{"model", "path", "the calibrated model (fitted.toml of `aerobpm calibrate`)"};
constexpr KeyDoc kName{"name", "text", "the target's name in the files and the report"};
constexpr KeyDoc kMeasuredCurve{"measured_curve", "path",
                                "the target's measured curve: the Eq. 3 distance to it, its density header"};

// The density in the header of the curve the model was calibrated on ([fit] measured_curve of fitted.toml).
double calibration_density(const std::string& model_file) {
  const ConfigTable fit = ConfigTable::load(model_file).table("fit");
  return fit.has("measured_curve") ? density_from_curve(fit.string("measured_curve")) : 0.0;
}

PredictionTarget read_target(const ConfigTable& g, const std::string& base) {
  PredictionTarget p;
  p.name = g.string(kName.key);
  if (g.has(kMeasuredCurve.key)) p.measured_curve = resolve_path(base, g.string(kMeasuredCurve.key));
  g.read(kTarget, p);
  if (!g.has(kDensity.key) && !p.measured_curve.empty()) p.density = density_from_curve(p.measured_curve);
  if (!(p.density > 0.0)) g.fail(kDensity.key, "give the density (or a measured curve with a density header)");
  return p;
}
}  // namespace

PredictionConfig read_prediction_config(const ConfigTable& root, const std::string& base,
                                        const std::string& model_override,
                                        const std::optional<std::string>& band_samples_option) {
  const ConfigTable t = root.table("prediction");
  PredictionConfig c;
  if (model_override.empty() && !t.has(kModel.key))
    t.fail(kModel.key, "no calibrated model: give [prediction] model = \"fitted.toml\" or --model");
  c.model_file = model_override.empty() ? resolve_path(base, t.string(kModel.key)) : model_override;
  if (!model_override.empty() && t.has(kModel.key)) (void)t.string(kModel.key);  // --model wins
  if (!fs::exists(c.model_file))
    t.fail(kModel.key,
           fmt::format("calibrated model '{}' does not exist (run `aerobpm calibrate` first)", c.model_file));
  PowerLawConfig law = read_power_law_config(t.table("power_law"), base);
  c.law = law.law, c.power_law_data = std::move(law.data), c.data_densities = law.data_densities;
  t.read(kPrediction, c);
  if (band_samples_option)
    c.band_samples = int(option_integer(kBandSamples, *band_samples_option, "--band-samples"));
  if (!t.has(kReferenceDensity.key)) c.reference_density = calibration_density(c.model_file);
  if (!(c.reference_density > 0.0))
    t.fail(kReferenceDensity.key, "not given, and the calibrated model's curve has no density_kg_m3 header");
  for (const ConfigTable& g : t.tables("target")) {
    c.targets.push_back(read_target(g, base));
    for (std::size_t k = 0; k + 1 < c.targets.size(); ++k)
      if (file_stem(c.targets[k].name) == file_stem(c.targets.back().name))
        g.fail("name", fmt::format("\"{}\" would write the same files as target \"{}\": give every target its own name",
                                   c.targets.back().name, c.targets[k].name));
  }
  if (c.targets.empty()) t.fail("target", "no [[prediction.target]] tables: nothing to predict");
  if (c.band_samples > 0) {
    // Named as the user gave the count: the option, or the config's key.
    const auto refuse = [&](const std::string& message) {
      if (band_samples_option) throw std::invalid_argument("--band-samples " + *band_samples_option + ": " + message);
      t.fail(kBandSamples.key, message);
    };
    const std::string path = (fs::path(c.model_file).parent_path() / "posterior.csv").string();
    if (!fs::exists(path))
      refuse(fmt::format("'{}' does not exist: the bands sample the calibration's posterior (calibrate with "
                         "posterior_runs > 0, or band_samples = 0)", path));
    c.posterior = read_posterior_samples(path);
    if (c.posterior->values.size() < std::size_t(c.band_samples))
      refuse(fmt::format("{} asked for, but '{}' holds {} samples", c.band_samples, path, c.posterior->values.size()));
  }
  return c;
}

std::string describe_prediction_keys() {
  std::vector<KeyRow> prediction = key_rows(kPrediction, PredictionConfig{});
  prediction.push_back(key_row(kModel, "(required, or --model)"));
  const std::vector<KeyRow> power_law = power_law_key_rows();
  std::vector<KeyRow> target = key_rows(kTarget, PredictionTarget{});
  target.push_back(key_row(kName, "(required)"));
  target.push_back(key_row(kMeasuredCurve, "none"));
  return "[prediction]\n" + key_table(prediction) + "\n[prediction.power_law]\n" + key_table(power_law) +
         "\n[[prediction.target]] (one table per target)\n" + key_table(target);
}

namespace {
PredictionJob read_job(ConfigTable root_table, const std::string& path, const std::string& base_dir,
                       const ExperimentOverrides& overrides, const std::optional<std::string>& band_samples_option) {
  PredictionJob job{read_experiment_config(std::move(root_table), path, base_dir, {"", overrides.output}), {}, {}};
  const ConfigTable& root = job.config.root;
  job.compression = read_compression_spec(root);
  job.prediction = read_prediction_config(root, job.config.base_dir, overrides.model_file, band_samples_option);
  root.finish();
  job.config.model = with_model_file(job.config.model, job.prediction.model_file);
  return job;
}
}  // namespace

PredictionJob read_prediction_job(const std::string& path, const ExperimentOverrides& overrides,
                                  const std::optional<std::string>& band_samples_option) {
  return read_job(ConfigTable::load(path), path, folder_of(path), overrides, band_samples_option);
}

PredictionJob read_prediction_job(ConfigTable root_table, const std::string& path, const std::string& base_dir,
                                  const ExperimentOverrides& overrides) {
  return read_job(std::move(root_table), path, base_dir, overrides, {});
}

std::vector<std::string> extrapolated_densities(const PredictionConfig& c) {
  std::vector<std::string> out;
  if (!c.data_densities) return out;
  // Not a structured binding: clang 14 cannot capture one in a lambda (the fuzz and TSan builds use it).
  const double lo = c.data_densities->first, hi = c.data_densities->second;
  const auto outside = [&](double rho) { return rho < lo || rho > hi; };
  if (outside(c.reference_density)) out.push_back(fmt::format("the reference ({:.4g} kg/m^3)", c.reference_density));
  for (const PredictionTarget& t : c.targets)
    if (outside(t.density)) out.push_back(fmt::format("{} ({:.4g} kg/m^3)", t.name, t.density));
  return out;
}

std::string file_stem(const std::string& name) {
  std::string s;
  for (char ch : name) s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return s;
}

std::string band_csv(const PredictionBand& band) {
  std::string s = fmt::format("# prediction band: {} samples of the calibration's posterior; the 5 %, 50 % and 95 % "
                              "quantiles of their curves\nstrain,p05_MPa,p50_MPa,p95_MPa,branch\n", band.samples);
  for (bool unloading : {false, true}) {
    const CurveBranch &lo = unloading ? band.lower.unload : band.lower.load,
                      &mid = unloading ? band.median.unload : band.median.load,
                      &hi = unloading ? band.upper.unload : band.upper.load;
    for (std::size_t i = 0; i < mid.size(); ++i)
      s += fmt::format("{:.6g},{:.8g},{:.8g},{:.8g},{}\n", mid.strain[i], lo.stress[i] * 1e-6, mid.stress[i] * 1e-6,
                       hi.stress[i] * 1e-6, unloading ? "unload" : "load");
  }
  return s;
}

std::string prediction_report(const PredictionConfig& c, const std::vector<PredictionItem>& items) {
  std::string md = fmt::format(
      "# Prediction across densities\n\nModel `{}` calibrated at rho_ref = {:.4g} kg/m^3; moduli scaled by "
      "E(rho)/E(rho_ref), bond law parameters unchanged.\n\n",
      c.model_file, c.reference_density);
  if (c.power_law_data.empty())
    md += fmt::format("Eq. 1 (given): ln E = {:.4f} + {:.4f} ln rho.\n\n", c.law.a, c.law.b);
  else
    md += fmt::format("Eq. 1 fitted to {} points (`{}`): ln E = **{:.4f}** (+- {:.4f}) + **{:.4f}** (+- {:.4f}) ln rho, "
                      "R^2 = {:.4f} (E in MPa, rho in kg/m^3; the paper: -11.25 + 3.11 ln rho).\n\n",
                      c.law.points, c.power_law_data, c.law.a, c.law.se_a, c.law.b, c.law.se_b, c.law.r2);
  if (const auto outside = extrapolated_densities(c); !outside.empty())
    md += fmt::format("**Extrapolated** beyond the densities of the Eq. 1 data ({:.4g} to {:.4g} kg/m^3), where the "
                      "power law is not backed by measurements: {}.\n\n",
                      c.data_densities->first, c.data_densities->second, fmt::join(outside, ", "));
  md += "| target | density (kg/m^3) | E / E_ref | E predicted (MPa) | E measured (MPa) | residual strain "
        "predicted | residual strain measured | Eq. 3 distance (MPa) | / area |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const PredictionItem& item : items) {
    std::string measured_residual, distance, rel, e_meas;
    if (item.cost) {
      measured_residual = fmt::format("{:.4f}", item.measured_residual_strain);
      distance = fmt::format("{:.4g}", item.cost->total() * 1e-6);
      rel = fmt::format("{:.3f}", item.cost->total() / item.measured_area);
      e_meas = fmt::format("{:.4g}", item.measured_modulus * 1e-6);
    }
    md += fmt::format("| {} | {:.4g} | {:.4f} | {:.4g} | {} | {:.4f} | {} | {} | {} |\n", item.target.name,
                      item.target.density, item.modulus_ratio, item.simulated_modulus * 1e-6, e_meas,
                      item.residual_strain, measured_residual, distance, rel);
  }
  if (c.band_samples > 0) {
    md += fmt::format("\n**Prediction bands** from {} samples of the calibration's posterior (`{}`): each sample's law "
                      "run at the target's density, and the 5-95 % range of their curves at every strain.\n\n"
                      "| target | median curve's Eq. 3 distance (MPa) | / area | measured points inside the band |\n"
                      "|---|---|---|---|\n",
                      c.band_samples, c.posterior ? c.posterior->path : "");
    for (const PredictionItem& item : items) {
      if (!item.band) continue;
      if (item.band->median_cost)
        md += fmt::format("| {} | {:.4g} | {:.3f} | {:.1f} % |\n", item.target.name,
                          item.band->median_cost->total() * 1e-6, item.band->median_cost->total() / item.measured_area,
                          100.0 * item.band->inside_share);
      else
        md += fmt::format("| {} | (no measured curve) | | |\n", item.target.name);
    }
  }
  return md + "\n![measured and predicted curves](prediction.png)\n\n";
}

PredictionJobResult run_prediction_job(const PredictionJob& job, const Ranks& ranks) {
  const ExperimentConfig& c = job.config;
  const PredictionConfig& pc = job.prediction;
  std::optional<FolderLock> lock;
  ranks.on_root([&] { lock.emplace(c.output.directory, "aerobpm predict " + c.path); });
  const WarningRecorder warnings;
  if (pc.power_law_data.empty())
    spdlog::info("Eq. 1: ln E = {:.4f} + {:.4f} ln rho (given)", pc.law.a, pc.law.b);
  else
    spdlog::info("Eq. 1 fitted to {} points of {}: ln E = {:.4f} (+- {:.4f}) + {:.4f} (+- {:.4f}) ln rho, R^2 = {:.4f}",
                 pc.law.points, pc.power_law_data, pc.law.a, pc.law.se_a, pc.law.b, pc.law.se_b, pc.law.r2);
  spdlog::info("calibrated at rho_ref = {:.4g} kg/m^3", pc.reference_density);
  if (const auto outside = extrapolated_densities(pc); !outside.empty())
    spdlog::warn("Eq. 1 extrapolated: {} outside the data's densities {:.4g} to {:.4g} kg/m^3 (flagged in "
                 "prediction.md)",
                 fmt::join(outside, ", "), pc.data_densities->first, pc.data_densities->second);
  log_model(c.model);
  const std::vector<Specimen> specimens = make_specimens_logged(c.specimens);

  PredictionJobResult out;
  OutputSet set;  // every target's files, the figure and the report replaced at once, or none
  std::vector<std::pair<std::string, std::string>> series;
  for (const auto& target : pc.targets) {
    Progress progress("predict " + target.name, specimens.size());
    PredictionItem item = predict_one(specimens, c.model, pc.law, pc.reference_density, target, job.compression,
                                      progress, pc.yield_stress_exponent, ranks);
    progress.finish();
    if (pc.band_samples > 0) {
      spdlog::info("{}: the band of {} posterior samples", target.name, pc.band_samples);
      item.band = predict_band(specimens, item, *pc.posterior, std::size_t(pc.band_samples), job.compression,
                               pc.yield_stress_exponent, ranks);
    }
    ranks.on_root([&] {  // the files: the root's
      out.paths.push_back(write_results(set, c.output.directory, "predicted_" + file_stem(target.name),
                                        item.run.mean, item.run.runs,
                                        {"prediction " + target.name, c.root.text(), c.specimens.seeds, {}}));
      if (!target.measured_curve.empty()) series.push_back({"measured " + target.name, target.measured_curve});
      series.push_back({"predicted " + target.name, out.paths.back().csv});
      if (pc.band_samples > 0) {
        const std::string band = (fs::path(c.output.directory) / ("band_" + file_stem(target.name) + ".csv")).string();
        set.write(band, band_csv(*item.band));
        series.push_back({"band " + target.name, band});
      }
    });
    spdlog::info("{}: rho = {:.4g} kg/m^3, E ratio {:.4f}, predicted E = {:.4g} MPa, residual strain {:.4f}{}",
                 target.name, target.density, item.modulus_ratio, item.simulated_modulus * 1e-6, item.residual_strain,
                 item.cost ? fmt::format(", Eq. 3 distance to the measured curve {:.4g} MPa ({:.3f} of its area)",
                                         item.cost->total() * 1e-6, item.cost->total() / item.measured_area)
                           : "");
    item.run.runs.clear();  // the curves and states are on disk; keep the memory of one target at a time
    out.items.push_back(std::move(item));
  }
  out.figure = (fs::path(c.output.directory) / "prediction.png").string();
  out.report = (fs::path(c.output.directory) / "prediction.md").string();
  ranks.on_root([&] {
    plot_curves(set, out.figure, series, "prediction across crosslinking degrees (Eq. 1)");
    set.write(out.report, prediction_report(pc, out.items) + warnings_markdown(warnings.messages()));
    set.commit();
  });
  return out;
}

}  // namespace aerobpm
