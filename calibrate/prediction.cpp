#include "calibrate/prediction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "calibrate/measured_curve.hpp"
#include "calibrate/modulus.hpp"
#include "io/input_error.hpp"
#include "io/text.hpp"

namespace aerobpm {

ModelSpec model_at_density(const ModelSpec& calibrated, const PowerLaw& law, double rho, double rho_ref,
                           double yield_stress_exponent) {
  // rho == rho_ref gives a ratio of exactly 1, so the calibrated model is reproduced bit for bit.
  if (rho == rho_ref) return calibrated;
  const double ratio = law.ratio(rho, rho_ref);
  ModelSpec m = calibrated.scaled(ratio);
  if (auto* law = std::get_if<AerogelStressYieldLaw>(&m.bond_law))
    law->sigma_y *= std::pow(ratio, yield_stress_exponent);
  return m;
}

PredictionItem predict_one(const std::vector<Specimen>& specimens, const ModelSpec& calibrated, const PowerLaw& law,
                           double rho_ref, const PredictionTarget& target, const CompressionSpec& compression,
                           Progress& progress, double yield_stress_exponent, const Ranks& ranks) {
  PredictionItem item;
  item.target = target;
  item.modulus_ratio = target.density == rho_ref ? 1.0 : law.ratio(target.density, rho_ref);
  item.model = model_at_density(calibrated, law, target.density, rho_ref, yield_stress_exponent);
  // The punch speed follows the wave speed sqrt(E / rho) (the masses stay): every density is then loaded equally
  // quasi-statically, and with a strain-based yield the run is exactly the calibrated one scaled by the ratio.
  CompressionSpec scaled = compression;
  scaled.punch_speed *= std::sqrt(item.modulus_ratio);
  item.run = run_compression_ensemble(specimens, item.model, scaled, progress, ranks);
  item.simulated_modulus = youngs_modulus(item.run.mean);
  for (const auto& r : item.run.runs) item.residual_strain += r.summary.residual_strain / double(item.run.runs.size());
  if (!target.measured_curve.empty()) {
    const MeasuredCurve m = read_measured_curve(target.measured_curve);
    item.cost = curve_distance(m.curve, item.run.mean);
    item.measured_area = curve_area(m.curve);
    item.measured_modulus = youngs_modulus(m.curve);
    item.measured_residual_strain = m.curve.unload.strain.back();
  }
  return item;
}

PosteriorSamples read_posterior_samples(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputFileError(path + ": cannot be read (the posterior's samples: calibrate with posterior_runs > 0)");
  PosteriorSamples s{path, {}, {}};
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (s.names.empty()) {
      s.names = fields;
      continue;
    }
    if (fields.size() != s.names.size())
      throw InputFileError(fmt::format("{}:{}: {} values for {} parameters", path, number, fields.size(), s.names.size()));
    std::vector<double> v;
    for (const std::string& f : fields) {
      const std::optional<double> x = whole_number(f);
      if (!x || !std::isfinite(*x)) throw InputFileError(fmt::format("{}:{}: '{}' is not a finite number", path, number, f));
      v.push_back(*x);
    }
    s.values.push_back(std::move(v));
  }
  if (s.names.empty()) throw InputFileError(path + ": no header line (the parameters' keys)");
  return s;
}

double quantile(std::vector<double>& values, double q) {
  std::sort(values.begin(), values.end());
  const double at = q * double(values.size() - 1);
  const std::size_t k = std::min(values.size() - 1, std::size_t(at));
  const double f = at - double(k);
  return k + 1 < values.size() ? values[k] + f * (values[k + 1] - values[k]) : values[k];
}

namespace {
// The law of the calibrated model with the sample's values for the keys it names.
ModelSpec with_sample(ModelSpec m, const PosteriorSamples& s, const std::vector<double>& values) {
  for (std::size_t j = 0; j < s.names.size(); ++j) {
    std::size_t k = 0;
    while (k < parameter_count(m.bond_law) && parameter_spec(m.bond_law, k).key != s.names[j]) ++k;
    if (k == parameter_count(m.bond_law))
      throw InputFileError(fmt::format("{}: '{}' is not a parameter of bond law '{}'", s.path, s.names[j],
                                       bond_law_name(m.bond_law)));
    set_parameter(m.bond_law, k, values[j]);
  }
  return m;
}

// The quantiles of the sample curves at the strains of `at`, branch by branch.
void band_branch(const CurveBranch& at, const std::vector<const CurveBranch*>& curves, bool unloading,
                 PredictionBand& band) {
  CurveBranch& lo = unloading ? band.lower.unload : band.lower.load;
  CurveBranch& mid = unloading ? band.median.unload : band.median.load;
  CurveBranch& hi = unloading ? band.upper.unload : band.upper.load;
  std::vector<double> v(curves.size());
  for (double e : at.strain) {
    for (std::size_t k = 0; k < curves.size(); ++k) v[k] = branch_value(*curves[k], e, unloading);
    lo.push(e, quantile(v, 0.05)), mid.push(e, quantile(v, 0.5)), hi.push(e, quantile(v, 0.95));
  }
}
}  // namespace

PredictionBand predict_band(const std::vector<Specimen>& specimens, const PredictionItem& item,
                            const PosteriorSamples& samples, std::size_t count, const CompressionSpec& compression,
                            double yield_stress_exponent, const Ranks& ranks) {
  if (count > samples.values.size())
    throw InputFileError(fmt::format("{}: {} samples, fewer than the {} asked for ([prediction] band_samples)",
                                     samples.path, samples.values.size(), count));
  // Each sample's law in the target's model: the moduli already scaled to the target's density (the law's
  // strains are kept; a stress-based yield is scaled as the prediction scales it).
  std::vector<ModelSpec> models;
  for (std::size_t k = 0; k < count; ++k) {
    ModelSpec m = with_sample(item.model, samples, samples.values[k]);
    if (auto* law = std::get_if<AerogelStressYieldLaw>(&m.bond_law))
      law->sigma_y *= std::pow(item.modulus_ratio, yield_stress_exponent);
    models.push_back(std::move(m));
  }
  CompressionSpec scaled = compression;
  scaled.punch_speed *= std::sqrt(item.modulus_ratio);
  const std::vector<EnsembleRun> runs = run_compression_ensembles(specimens, models, scaled, ranks);
  PredictionBand band;
  band.samples = count;
  std::vector<const CurveBranch*> load, unload;
  for (const EnsembleRun& r : runs) load.push_back(&r.mean.load), unload.push_back(&r.mean.unload);
  band_branch(item.run.mean.load, load, false, band);
  band_branch(item.run.mean.unload, unload, true, band);
  if (!item.target.measured_curve.empty()) {
    const MeasuredCurve m = read_measured_curve(item.target.measured_curve);
    band.median_cost = curve_distance(m.curve, band.median);
    std::size_t inside = 0, total = 0;
    for (bool unloading : {false, true}) {
      const CurveBranch& b = unloading ? m.curve.unload : m.curve.load;
      for (std::size_t i = 0; i < b.size(); ++i, ++total) {
        const double lo = branch_value(unloading ? band.lower.unload : band.lower.load, b.strain[i], unloading);
        const double hi = branch_value(unloading ? band.upper.unload : band.upper.load, b.strain[i], unloading);
        inside += b.stress[i] >= lo && b.stress[i] <= hi;
      }
    }
    band.inside_share = total ? double(inside) / double(total) : 0.0;
  }
  return band;
}

}  // namespace aerobpm
