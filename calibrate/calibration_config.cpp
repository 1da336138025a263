#include "calibrate/calibration_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <filesystem>

#include "experiments/specimen_source.hpp"

namespace aerobpm {

namespace {
constexpr std::array kCalibration{
    ParamSpec{"initial_step", 1.0, 0.05, 1e-6, 10.0, "initial simplex: each coordinate x (1 + initial_step) (fminsearch)"},
    ParamSpec{"xtol_rel", 1.0, 1e-4, 0.0, 1.0, "stop when the simplex moves the parameters less than this (relative)"},
    ParamSpec{"ftol_rel", 1.0, 1e-4, 0.0, 1.0, "stop when the cost improves less than this (relative)"},
    ParamSpec{"max_evaluations", 1.0, 0, 0, 1e6, "at most this many simplex evaluations (0: 200 per parameter)"},
    ParamSpec{"modulus_tolerance", 1.0, 0.005, 1e-6, 1.0, "step 1 ends when E_sim is within this of E_measured"},
    ParamSpec{"max_modulus_runs", 1.0, 3, 1, 100, "at most this many step-1 runs"},
    ParamSpec{"modulus_speed_ratio", 1.0, 0.25, 1e-3, 1.0, "step-1 elastic runs at this fraction of the punch speed"},
};
}  // namespace

CalibrationConfig read_calibration_config(const ConfigTable& root, const BondLawChoice& law, const std::string& base) {
  const ConfigTable t = root.table("calibration");
  CalibrationConfig c;
  c.measured_curve = resolve_path(base, t.string("measured_curve"));
  if (!std::filesystem::exists(c.measured_curve))
    t.fail("measured_curve", fmt::format("file '{}' does not exist", c.measured_curve));
  const auto& info = bond_law_info(law.kind);
  CalibrationSpec& s = c.spec;
  if (t.has("fit")) {
    for (const auto& key : t.strings("fit")) {
      auto it = std::find_if(info.params.begin(), info.params.end(), [&](const ParamSpec& p) { return p.key == key; });
      if (it == info.params.end()) {
        std::string known;
        for (const auto& p : info.params) known += fmt::format(" {}", p.key);
        t.fail("fit", fmt::format("'{}' is not a parameter of bond law '{}' (its parameters:{})", key, info.name, known));
      }
      s.fit.push_back(std::size_t(it - info.params.begin()));
    }
  } else {
    for (std::size_t k = 0; k < info.params.size(); ++k) s.fit.push_back(k);
  }
  auto bounds = [&](const char* key, std::vector<double>& out, bool lower) {
    if (t.has(key)) {
      const auto v = t.numbers(key);
      if (v.size() != s.fit.size())
        t.fail(key, fmt::format("expected {} values (one per fitted parameter), found {}", s.fit.size(), v.size()));
      for (std::size_t k = 0; k < v.size(); ++k) out.push_back(v[k] * info.params[s.fit[k]].to_si);
    } else {
      for (std::size_t k : s.fit)
        out.push_back((lower ? info.params[k].min : info.params[k].max) * info.params[k].to_si);
    }
  };
  bounds("lower", s.lower, true);
  bounds("upper", s.upper, false);
  for (std::size_t k = 0; k < s.fit.size(); ++k)
    if (!(s.lower[k] < s.upper[k])) t.fail("lower", fmt::format("lower bound {} is not below the upper bound {}", s.lower[k], s.upper[k]));
  s.initial_step = t.param(kCalibration[0]);
  s.xtol_rel = t.param(kCalibration[1]);
  s.ftol_rel = t.param(kCalibration[2]);
  s.max_evaluations = int(t.param(kCalibration[3]));
  s.modulus_tolerance = t.param(kCalibration[4]);
  s.max_modulus_runs = int(t.param(kCalibration[5]));
  s.modulus_speed_ratio = t.param(kCalibration[6]);
  s.fit_modulus = t.boolean("fit_modulus", true);
  if (t.has("modulus_window")) {
    const auto w = t.numbers("modulus_window");
    if (w.size() != 2 || !(w[0] >= 0.0 && w[0] < w[1]))
      t.fail("modulus_window", "expected [from, to] strains with 0 <= from < to");
    s.window = {w[0], w[1]};
  }
  return c;
}

std::string describe_calibration_keys() {
  return "[calibration]\n" + describe(kCalibration) +
         "| `measured_curve` | (required) | path | the curve to fit (CSV, see configs/curves/) |\n"
         "| `fit` | all law parameters | keys | which bond law parameters the simplex varies |\n"
         "| `lower`, `upper` | the declared ranges | one per fitted parameter | bounds of the simplex |\n"
         "| `fit_modulus` | true | bool | step 1: fit E_b to the measured modulus first |\n"
         "| `modulus_window` | [0.01, 0.04] | strains | where the modulus is the least-squares slope |\n";
}

}  // namespace aerobpm
