#include "calibrate/joint_curves.hpp"

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "experiments/bending_config.hpp"
#include "experiments/ensemble.hpp"
#include "experiments/run_log.hpp"

namespace aerobpm {

namespace {
constexpr std::array<Field<JointCurve>, 1> kCurve{{
    {{"weight", 1.0, 0.0, 1e6, "the curve's share of the cost: weight x its Eq. 3 distance relative to its area"},
     &JointCurve::weight},
}};
constexpr KeyDoc kExperiment{"experiment", "compression | bending", "the test the curve was measured in"};
constexpr KeyDoc kMeasuredCurve{"measured_curve", "path",
                                "the curve (CSV: strain,stress_MPa,... or displacement_mm,force_N,...)"};
constexpr KeyDoc kSpecimen{"specimen", "table", "bending: its specimens ([specimen] of `aerobpm bend`)"};
constexpr KeyDoc kBending{"bending", "table", "bending: its protocol ([bending] of `aerobpm bend`)"};

std::string stem(const std::string& path) {
  std::string s;
  for (char ch : std::filesystem::path(path).stem().string()) s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return s;
}

CurveExperiment read_experiment(const ConfigTable& g) {
  const std::string e = g.string(kExperiment.key, "compression");
  if (e == "compression") return CurveExperiment::compression;
  if (e == "bending") return CurveExperiment::bending;
  g.fail(kExperiment.key, fmt::format("'{}' is not an experiment; the experiments: compression, bending", e));
}

// The curve's density and its modulus ratio by Eq. 1.
void set_density(JointCurve& j, JointCurves& joint, const ConfigTable& calibration, const ConfigTable& g) {
  const std::optional<double> own = j.measured.number(std::string(kAerogelDensity.key));
  j.density = own.value_or(joint.reference_density);
  if (!own) return;  // without a header: at the measured curve's density
  if (!(j.density >= kAerogelDensity.min && j.density <= kAerogelDensity.max))
    g.fail(kMeasuredCurve.key, fmt::format("{}: header density_kg_m3 = {} is outside [{}, {}]", j.measured.path,
                                           j.density, kAerogelDensity.min, kAerogelDensity.max));
  if (j.density == joint.reference_density) return;
  if (!(joint.reference_density > 0.0))
    g.fail(kMeasuredCurve.key, fmt::format("{} is at {} kg/m^3, but the calibration's measured curve has no "
                                           "density_kg_m3 header to scale its moduli from", j.measured.path, j.density));
  if (!calibration.has("power_law"))
    g.fail(kMeasuredCurve.key, fmt::format("{} is at {} kg/m^3, the measured curve at {} kg/m^3: give Eq. 1 as "
                                           "[calibration.power_law] (data = \"modulus_vs_density.csv\", or a and b)",
                                           j.measured.path, j.density, joint.reference_density));
  j.modulus_ratio = joint.power_law.law.ratio(j.density, joint.reference_density);
}

// A curve table's experiment, measured curve (its quantity and branches checked against the experiment) and weight.
JointCurve read_curve(const ConfigTable& g, const std::string& base, const CompressionSpec& compression) {
  JointCurve j;
  j.experiment = read_experiment(g);
  const bool bending = j.experiment == CurveExperiment::bending;
  const std::string path = resolve_path(base, g.string(kMeasuredCurve.key));
  if (!std::filesystem::exists(path)) g.fail(kMeasuredCurve.key, fmt::format("file '{}' does not exist", path));
  if (bending) j.bending = read_bending_spec(g);
  j.measured = read_measured_curve(path, RequiredBranches::loading);
  const CurveQuantity expected = bending ? CurveQuantity::force_displacement : CurveQuantity::stress_strain;
  if (j.measured.quantity != expected)
    g.fail(kMeasuredCurve.key, fmt::format("{} holds {}, but the curve's experiment is {}", path,
                                           j.measured.quantity == CurveQuantity::stress_strain
                                               ? "stress against strain (a compression curve)"
                                               : "force against displacement (a bending curve)",
                                           bending ? "bending" : "compression"));
  const bool unload = bending ? j.bending.unload : compression.unload;
  if (unload && j.measured.curve.unload.size() < 2)
    g.fail(kMeasuredCurve.key, fmt::format("{} has no unloading branch (2 'unload' rows or more), but the {} test "
                                           "unloads ({} unload = true)", path, bending ? "bending" : "compression",
                                           bending ? "[calibration.curve.bending]" : "[compression]"));
  if (!unload) j.measured.curve.unload = {};
  g.read(kCurve, j);
  j.name = stem(path);
  return j;
}

// How curve j is run: a bending curve by its own protocol and specimens, a compression curve by the calibration's
// [compression] at the punch speed of its density; either must reach the curve's end.
void read_run(JointCurve& j, const ConfigTable& g, const std::string& base, const CompressionSpec& compression) {
  const double largest = j.measured.curve.load.strain.back();
  if (j.experiment == CurveExperiment::compression) {
    j.compression = compression;
    j.compression.punch_speed *= std::sqrt(j.modulus_ratio);
    if (compression.max_strain + 0.5 * compression.strain_spacing < largest)
      g.fail(kMeasuredCurve.key, fmt::format("its largest strain {} is beyond [compression] max_strain {}", largest,
                                             compression.max_strain));
    return;
  }
  if (j.bending.max_displacement + 0.5 * j.bending.spacing < largest)
    g.table(kBending.key).fail("max_displacement_mm", fmt::format("{} mm is below the largest displacement {} mm of {}",
                                                                  j.bending.max_displacement * 1e3, largest * 1e3,
                                                                  j.measured.path));
  if (!g.has(kSpecimen.key))
    g.fail(kSpecimen.key, "a bending curve needs its own specimens: give [calibration.curve.specimen] with config "
                          "and seeds (or files), as a bending config's [specimen]");
  j.source = read_specimen_source(g, base);
}
}  // namespace

JointCurves read_joint_curves(const ConfigTable& calibration, const std::string& base, const MeasuredCurve& measured,
                              const CompressionSpec& compression, std::size_t cost_grid) {
  JointCurves joint;
  joint.reference_density = measured.number(std::string(kAerogelDensity.key)).value_or(0.0);
  if (calibration.has("power_law")) joint.power_law = read_power_law_config(calibration.table("power_law"), base);
  const double reference_area = curve_area(measured.curve, cost_grid);
  for (const ConfigTable& g : calibration.tables("curve")) {
    JointCurve j = read_curve(g, base, compression);
    for (const JointCurve& other : joint.curves)
      if (other.name == j.name)
        g.fail(kMeasuredCurve.key, fmt::format("'{}' would write the same files as the curve '{}': give every curve a "
                                               "file name of its own", j.measured.path, other.measured.path));
    set_density(j, joint, calibration, g);
    const double area = curve_area(j.measured.curve, cost_grid);
    if (!(area > 0.0)) g.fail(kMeasuredCurve.key, fmt::format("{}: the area under the curve is zero", j.measured.path));
    j.scale = j.weight * reference_area / area;
    read_run(j, g, base, compression);
    joint.curves.push_back(std::move(j));
  }
  return joint;
}

void make_joint_specimens(JointCurves& joint, const ConfigTable& calibration, const ModelSpec& model) {
  const std::vector<ConfigTable> tables = calibration.tables("curve");
  for (std::size_t k = 0; k < joint.curves.size(); ++k) {
    JointCurve& j = joint.curves[k];
    if (j.experiment != CurveExperiment::bending) continue;
    j.specimens = make_specimens_logged(j.source);
    check_punch_speed(tables[k], j.specimens, joint_model(j, model), j.bending);
  }
}

std::vector<KeyRow> joint_curve_key_rows() {
  std::vector<KeyRow> rows = key_rows(kCurve, JointCurve{});
  rows.push_back(key_row(kExperiment, "compression"));
  rows.push_back(key_row(kMeasuredCurve, "(required)"));
  rows.push_back(key_row(kSpecimen, "(bending: required)"));
  rows.push_back(key_row(kBending, "the defaults of `aerobpm bend`"));
  return rows;
}

ModelSpec joint_model(const JointCurve& j, const ModelSpec& m) {
  return j.modulus_ratio == 1.0 ? m : m.scaled(j.modulus_ratio);
}

std::vector<Curve> simulate_joint_curve(const JointCurve& j, const std::vector<ModelSpec>& models,
                                        const std::vector<Specimen>& calibration_specimens, const Ranks& ranks) {
  std::vector<ModelSpec> scaled;
  for (const ModelSpec& m : models) scaled.push_back(joint_model(j, m));
  std::vector<Curve> curves;
  if (j.experiment == CurveExperiment::compression) {
    for (EnsembleRun& e : run_compression_ensembles(calibration_specimens, scaled, j.compression, ranks))
      curves.push_back(std::move(e.mean));
    return curves;
  }
  const auto one = [&](const Specimen& s, std::size_t, std::size_t m, std::size_t task) {
    return run_bending(s, scaled[m], j.bending, Progress::silent(), task);
  };
  const auto variant = [&](std::size_t m) { return fmt::format("{} model {}", j.name, m + 1); };
  for (BendingEnsemble& e : run_ensembles<BendingRun>(j.specimens, scaled.size(), one, variant, ranks))
    curves.push_back(std::move(e.mean));
  return curves;
}

CostTerms joint_distance(const std::vector<JointCurve>& curves, const std::vector<Curve>& simulated, std::size_t grid) {
  CostTerms sum;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const CostTerms t = curve_distance(curves[k].measured.curve, simulated[k], grid);
    sum.load += curves[k].scale * t.load, sum.unload += curves[k].scale * t.unload;
  }
  return sum;
}

}  // namespace aerobpm
