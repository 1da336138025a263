#include "calibrate/calibration_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <filesystem>

#include "calibrate/joint_curves.hpp"
#include "calibrate/space_mapping_config.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm {

namespace {
constexpr std::array<Field<CalibrationSpec>, 26> kCalibration{{
    {{"global_points", 1.0, 0, 10000, "the global phase: this many costs on a Latin hypercube over the bounds"},
     &CalibrationSpec::global_points},
    {{"starts", 1.0, 1, 100, "a simplex from the start and from the best (starts - 1) points of the global phase"},
     &CalibrationSpec::starts},
    {{"global_seed", 1.0, 0, 1e15, "the seed of the global phase's Latin hypercube"}, &CalibrationSpec::global_seed},
    {{"population", 1.0, 5, 1000, "cmaes, xnes, sade, pso: points per generation (one batch)"},
     &CalibrationSpec::population},
    {{"sigma0", 1.0, 1e-3, 1.0, "cmaes, xnes: the first generation's spread, a fraction of the box (log scale)"},
     &CalibrationSpec::sigma0},
    {{"initial_step", 1.0, 1e-6, 10.0, "initial simplex: each coordinate x (1 + initial_step) (fminsearch)"},
     &CalibrationSpec::initial_step},
    {{"xtol_rel", 1.0, 0.0, 1.0, "stop when the simplex moves the parameters less than this (relative)"},
     &CalibrationSpec::xtol_rel},
    {{"ftol_rel", 1.0, 0.0, 1.0, "stop when the cost improves less than this (relative)"}, &CalibrationSpec::ftol_rel},
    {{"max_evaluations", 1.0, 0, 1e6, "at most this many simplex evaluations (0: 200 per parameter)"},
     &CalibrationSpec::max_evaluations},
    {{"restarts", 1.0, 0, 100, "at most this many restarts from the best point, while one lowers the cost by ftol_rel"},
     &CalibrationSpec::restarts},
    {{"restart_step", 1.0, 1e-6, 10.0, "a restart's (larger) simplex: each coordinate x (1 + restart_step)"},
     &CalibrationSpec::restart_step},
    {{"unstable_retries", 1.0, 0, 10,
      "a run that goes unstable is run again at half the time step safety, up to this many times"},
     &CalibrationSpec::unstable_retries},
    {{"noise_samples", 1.0, 0, 20,
      "the cost's noise from this many 1e-9 perturbations; the simplex stops when its costs differ by less (0: off)"},
     &CalibrationSpec::noise_samples},
    {{"replicate_samples", 1.0, 3, 50,
      "the assessment: this many 1e-9 realisations of the optimum for its noise and its replicate level"},
     &CalibrationSpec::replicate_samples},
    {{"valley_runs", 1.0, 0, 200,
      "the assessment: where the local model reads a valley, its profile at +-5 % checked by up to this many runs a "
      "side (0: off)"},
     &CalibrationSpec::valley_runs},
    {{"posterior_runs", 1.0, 0, 10000,
      "the posterior: runs a pass over a region around the optimum for its surrogate, one or two passes (0: none)"},
     &CalibrationSpec::posterior_runs},
    {{"posterior_checks", 1.0, 0, 100, "the posterior: fresh runs at its samples that check the surrogate"},
     &CalibrationSpec::posterior_checks},
    {flag("assess_uncertainty", "after the fit: an interval and a verdict per parameter (design around the optimum)"),
     &CalibrationSpec::assess_uncertainty},
    {flag("fit_modulus", "step 1: fit E_b to the measured modulus first"), &CalibrationSpec::fit_modulus},
    {{"modulus_tolerance", 1.0, 1e-6, 1.0, "step 1 ends when E_sim is within this of E_measured"},
     &CalibrationSpec::modulus_tolerance},
    {{"max_modulus_runs", 1.0, 1, 100, "at most this many step-1 runs"}, &CalibrationSpec::max_modulus_runs},
    {{"linearity_tolerance", 1.0, 0.0, 0.5,
      "step 1 takes the part of modulus_window where the curve stays within this of a line (relative; 0: all)"},
     &CalibrationSpec::linearity_tolerance},
    {{"max_consistency_rounds", 1.0, 0, 20,
      "after step 2: rescale E_b and repeat step 2 while the fitted law's modulus misses by > modulus_tolerance"},
     &CalibrationSpec::max_consistency_rounds},
    {{"modulus_speed_ratio", 1.0, 1e-3, 1.0, "step-1 elastic runs at this fraction of the punch speed"},
     &CalibrationSpec::modulus_speed_ratio},
    {flag("modulus_per_law",
          "with fit_modulus, step 2 gives each law the E_b of the measured modulus (a short run); false: step 1's"),
     &CalibrationSpec::modulus_per_law},
    {flag("loading_first", "step 2 fits the loading parameters to the loading branch first, then alpha, then all"),
     &CalibrationSpec::loading_first},
}};

// The keys that are not single numbers, each read by its own function below.
constexpr KeyDoc kMeasuredCurve{"measured_curve", "path", "the curve to fit (CSV, see configs/curves/)"};
constexpr KeyDoc kFit{"fit", "keys", "which bond law parameters the simplex varies"};
constexpr KeyDoc kBounds{"bounds", "table: parameter = [lower, upper]",
                         "the box of step 2's search, per fitted parameter by its key"};
constexpr KeyDoc kMethod{"method", "name", "the search of step 2 (calibrate/optimizer.hpp)"};
constexpr KeyDoc kModulusWindow{"modulus_window", "strains", "where the modulus is the least-squares slope"};

std::string read_measured_curve_path(const ConfigTable& t, const std::string& base) {
  const std::string path = resolve_path(base, t.string(kMeasuredCurve.key));
  if (!std::filesystem::exists(path)) t.fail(kMeasuredCurve.key, fmt::format("file '{}' does not exist", path));
  return path;
}

// The indices of the law parameters that `fit` names; all of them when it is absent.
std::vector<std::size_t> read_fit(const ConfigTable& t, const BondLaw& law) {
  const std::size_t n = parameter_count(law);
  std::vector<std::size_t> fit;
  if (!t.has(kFit.key)) {
    for (std::size_t k = 0; k < n; ++k) fit.push_back(k);
    return fit;
  }
  for (const auto& key : t.strings(kFit.key)) {
    std::size_t k = 0;
    while (k < n && parameter_spec(law, k).key != key) ++k;
    if (k == n) {
      std::string known;
      for (std::size_t j = 0; j < n; ++j) known += fmt::format(" {}", parameter_spec(law, j).key);
      t.fail(kFit.key, fmt::format("'{}' is not a parameter of bond law '{}' (its parameters:{})", key,
                                   bond_law_name(law), known));
    }
    if (std::find(fit.begin(), fit.end(), k) != fit.end())
      t.fail(kFit.key, fmt::format("'{}' is named twice: give each parameter once", key));
    fit.push_back(k);
  }
  return fit;
}

// The form of the bounds before they were named: values in the order of `fit`. Refused with the table that
// says the same, so that an old config can be rewritten by copying the message.
void refuse_positional_bounds(const ConfigTable& t, const BondLaw& law, const std::vector<std::size_t>& fit) {
  for (const char* key : {"lower", "upper"}) {
    if (!t.has(key)) continue;
    const auto lower = t.has("lower") ? t.numbers("lower") : std::vector<double>{};
    const auto upper = t.has("upper") ? t.numbers("upper") : std::vector<double>{};
    std::string table = "[calibration.bounds]";
    for (std::size_t k = 0; k < fit.size(); ++k) {
      const ParamSpec& p = parameter_spec(law, fit[k]);
      table += fmt::format("\n{} = [{}, {}]", p.key, k < lower.size() ? lower[k] : p.min,
                           k < upper.size() ? upper[k] : p.max);
    }
    t.fail(key, fmt::format("bounds are named per parameter now; instead of lower / upper write\n{}", table));
  }
}

// [calibration.bounds]: [lower, upper] (SI) per fitted parameter, inside the parameter's declared range; the ends
// of the declared range for a parameter it does not name.
void read_bounds(const ConfigTable& t, const BondLaw& law, CalibrationSpec& s) {
  refuse_positional_bounds(t, law, s.fit);
  const ConfigTable b = t.table(kBounds.key);
  for (std::size_t k = 0; k < parameter_count(law); ++k)
    if (b.has(parameter_spec(law, k).key) && std::find(s.fit.begin(), s.fit.end(), k) == s.fit.end())
      b.fail(parameter_spec(law, k).key, "is not fitted (see `fit`): a bound of a parameter held at its value");
  for (std::size_t k : s.fit) {
    const ParamSpec& p = parameter_spec(law, k);
    double lo = p.min, hi = p.max;
    if (b.has(p.key)) {
      const auto v = b.numbers(p.key);
      if (v.size() != 2) b.fail(p.key, fmt::format("expected [lower, upper], found {} values", v.size()));
      for (double x : v)
        if (!(x >= p.min && x <= p.max))
          b.fail(p.key, fmt::format("bound {} is outside the declared range [{}, {}] of {} ({})", x, p.min, p.max,
                                    p.key, p.meaning));
      if (!(v[0] < v[1])) b.fail(p.key, fmt::format("lower bound {} is not below the upper bound {}", v[0], v[1]));
      lo = v[0], hi = v[1];
    }
    s.lower.push_back(lo * p.to_si);
    s.upper.push_back(hi * p.to_si);
  }
}

// The simplex starts at the start model's values: each must lie within its bounds, or NLopt refuses the problem
// only after step 1 has run.
void check_start_inside(const ConfigTable& t, const BondLaw& law, const CalibrationSpec& s) {
  for (std::size_t k = 0; k < s.fit.size(); ++k) {
    const ParamSpec& p = parameter_spec(law, s.fit[k]);
    const double start = parameter(law, s.fit[k]);
    if (!(start >= s.lower[k] && start <= s.upper[k]))
      t.table(kBounds.key).fail(
          p.key, fmt::format("the start {} = {} (the model's value) lies outside the bounds [{}, {}]: widen them or "
                             "start inside them (--start or the [model] table)",
                             p.key, start / p.to_si, s.lower[k] / p.to_si, s.upper[k] / p.to_si));
  }
}

void read_method(const ConfigTable& t, SearchMethod& method) {
  if (!t.has(kMethod.key)) return;
  const std::string name = t.string(kMethod.key);
  const auto m = method_from_name(name);
  if (!m) t.fail(kMethod.key, fmt::format("'{}' is not a method; the methods: {}", name, method_names()));
  method = *m;
}

void read_modulus_window(const ConfigTable& t, ModulusWindow& window) {
  if (!t.has(kModulusWindow.key)) return;
  const auto w = t.numbers(kModulusWindow.key);
  if (w.size() != 2 || !(w[0] >= 0.0 && w[0] < w[1]))
    t.fail(kModulusWindow.key, "expected [from, to] strains with 0 <= from < to");
  window = {w[0], w[1]};
}
}  // namespace

Fields<CalibrationSpec> calibration_params() { return kCalibration; }

CalibrationConfig read_calibration_config(const ConfigTable& root, const BondLaw& law, const std::string& base) {
  const ConfigTable t = root.table("calibration");
  CalibrationConfig c;
  c.measured_curve = read_measured_curve_path(t, base);
  CalibrationSpec& s = c.spec;
  s.fit = read_fit(t, law);
  read_bounds(t, law, s);
  check_start_inside(t, law, s);
  t.read(kCalibration, s);
  read_modulus_window(t, s.window);
  read_method(t, s.method);
  if (s.global_points > 0 && s.starts < 2)
    t.fail("global_points", fmt::format("{} design points would not be used with starts = 1: the design only "
                                        "supplies the further starts (give starts >= 2, or global_points = 0)",
                                        s.global_points));
  if (s.starts > 1 + s.global_points)
    t.fail("starts", fmt::format("{} starts need at least {} global_points (the user's start and one design point per "
                                 "further start); found global_points = {}", s.starts, s.starts - 1, s.global_points));
  // The posterior's surrogate is a full quadratic in the fitted parameters, fitted to the optimum and these runs.
  const std::size_t n = s.fit.size(), terms = (n + 1) * (n + 2) / 2;
  if (s.posterior_runs > 0 && std::size_t(s.posterior_runs) + 1 < terms)
    t.fail("posterior_runs", fmt::format("{} runs cannot fit the posterior's quadratic in {} parameters: it needs at "
                                         "least {} (with the optimum, {} terms); 0: no posterior",
                                         s.posterior_runs, n, terms - 1, terms));
  return c;
}

std::string describe_calibration_keys() {
  const CalibrationSpec defaults;
  std::vector<KeyRow> rows = key_rows(kCalibration, defaults);
  rows.push_back(key_row(kMeasuredCurve, "(required)"));
  rows.push_back(key_row(kFit, "all law parameters"));
  rows.push_back(key_row(kBounds, "the declared ranges"));
  rows.push_back(key_row(kMethod, std::string(method_name(defaults.method))));
  rows.push_back(key_row(kModulusWindow, fmt::format("[{}, {}]", defaults.window.from, defaults.window.to)));
  return "[calibration]\n" + key_table(rows) + describe_joint_keys() + describe_space_mapping_keys();
}

std::string describe_joint_keys() {
  return "\n[calibration.power_law] (joint curves at other densities: Eq. 1)\n" + key_table(power_law_key_rows()) +
         "\n[[calibration.curve]] (one table per curve fitted together with measured_curve)\n" +
         key_table(joint_curve_key_rows());
}

}  // namespace aerobpm
