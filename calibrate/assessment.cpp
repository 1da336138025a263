#include "calibrate/assessment.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "calibrate/valley_check.hpp"

namespace aerobpm {

namespace {
// The points of the local design around x (without x itself), clamped into the bounds.
std::vector<std::vector<double>> local_design_points(const std::vector<double>& x, const CalibrationSpec& spec) {
  const std::size_t n = x.size();
  const auto design = local_design(n, spec.uncertainty.design_step);
  std::vector<std::vector<double>> points;
  for (std::size_t d = 1; d < design.size(); ++d) {  // design[0] is the optimum itself
    std::vector<double> point(n);
    for (std::size_t k = 0; k < n; ++k)
      point[k] = std::clamp(x[k] * (1.0 + design[d][k]), std::min(spec.lower[k], spec.upper[k]),
                            std::max(spec.lower[k], spec.upper[k]));
    points.push_back(std::move(point));
  }
  return points;
}

// What the local model is fitted to: points relative to the optimum x (u = point / x - 1), and their costs.
struct LocalSamples {
  const std::vector<double>& x;
  std::vector<std::vector<double>> u;
  std::vector<double> costs;

  void add(const std::vector<double>& point, double cost) {
    std::vector<double> rel(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) rel[k] = point[k] / x[k] - 1.0;
    u.push_back(std::move(rel));
    costs.push_back(cost);
  }
};

// The optimum, its noise points (out.optimum_noise) and the design points around it; the last two computed ahead
// as one batch.
void sample_around(Objective& obj, const CalibrationSpec& spec, LocalSamples& s, CalibrationResult& out) {
  const std::vector<double>& x = s.x;
  const int noise_count = std::max(spec.noise_samples, spec.replicate_samples);
  const auto design = local_design_points(x, spec);
  std::vector<std::vector<double>> batch = noise_points(x, std::size_t(noise_count));
  batch.insert(batch.end(), design.begin(), design.end());
  obj.prefetch(batch);
  out.optimum_noise = obj.measure_noise(x, obj.best_cost(), noise_count);
  const auto noise = noise_points(x, out.optimum_noise->samples.size() - 1);
  s.add(x, obj.best_cost());
  for (std::size_t j = 0; j < noise.size(); ++j) s.add(noise[j], out.optimum_noise->samples[j + 1]);
  for (std::size_t d = 0; d < design.size(); ++d)
    s.add(design[d], obj.extra_cost(design[d], "uncertainty", int(d) + 1, int(design.size())));
}

// Reused: the simplex's own evaluations within twice the design step h (same E_b and held parameters).
void add_logged_neighbours(const Objective& obj, double h, LocalSamples& s) {
  const std::vector<double>& x = s.x;
  const std::size_t n = x.size();
  const std::vector<double> key = log_key(obj.model());
  for (const Evaluation& e : obj.log().entries()) {
    // A tied E_b differs from law to law; a fixed one must be the optimum's (not a check round's before).
    if (e.stage != "simplex" || (!obj.tied() && e.params[0] != key[0])) continue;
    std::vector<double> point(n);
    bool near = true;
    for (std::size_t k = 0; k < n; ++k) {
      point[k] = e.params[obj.fit()[k] + 1];
      near = near && std::abs(point[k] / x[k] - 1.0) <= 2.0 * h;
    }
    if (near && point != x) s.add(point, e.cost);
  }
}

// Whether the runs should check parameter k's valley: the cost rises within the determined width with the
// others fixed, yet the quadratic's profile stays within the threshold beyond it.
bool valley_to_check(const ParameterInterval& iv, const UncertaintySpec& u) {
  return iv.verdict != Determination::determined && iv.conditional_half_width <= u.determined;
}

std::string side_costs(const ValleyCheck& c) {
  return fmt::format("{:.3g} and {:.3g} MPa in {} and {} runs", c.sides[0].cost * 1e-6, c.sides[1].cost * 1e-6,
                     c.sides[0].runs, c.sides[1].runs);
}

// The quadratic's valleys checked by runs (valley_check.hpp; the runs join the local sample, so a lower point
// among them makes a slope). Where the cost rises above the threshold on both sides, the profile leaves it within
// +-t: determined, with +-t as the interval (the runs bound it; they do not locate its edge).
void check_valleys(Objective& obj, const CalibrationSpec& spec, LocalSamples& s, CalibrationResult& out) {
  const UncertaintySpec& u = spec.uncertainty;
  const std::vector<ParameterInterval> quadratic = out.intervals;
  const int checks = int(std::count_if(quadratic.begin(), quadratic.end(),
                                       [&](const ParameterInterval& iv) { return valley_to_check(iv, u); }));
  if (spec.valley_runs == 0 || checks == 0) return;
  int index = 0;
  const CostFunction cost = [&](const std::vector<double>& p) {
    const double c = obj.extra_cost(p, "valley", ++index, 2 * checks * spec.valley_runs);
    s.add(p, c);
    return c;
  };
  for (std::size_t k = 0; k < quadratic.size(); ++k) {
    if (!valley_to_check(quadratic[k], u)) continue;
    const ValleyCheck c = check_valley({s.x, k, quadratic, spec.lower, spec.upper, obj.best_cost(),
                                        out.interval_threshold, u.determined, u.design_step, spec.valley_runs},
                                       cost);
    ParameterInterval& iv = out.intervals[k];
    if (c.sides.empty()) continue;
    if (!c.rises()) {
      iv.reason += fmt::format("; runs along the valley confirm it (at {:+.3g} % the others reach {:.3g} MPa)",
                               100.0 * (c.sides[0].within ? c.sides[0] : c.sides[1]).move,
                               std::min(c.sides[0].cost, c.sides[1].cost) * 1e-6);
      continue;
    }
    iv.reason = fmt::format("the cost rises above its noise within +-{:.3g} %: held there with the others "
                            "minimised it stays above the threshold ({}); the local model had read: {}",
                            100.0 * u.determined, side_costs(c), iv.reason);
    iv.verdict = Determination::determined;
    iv.profile_half_width = u.determined;
    const double a = iv.value * (1.0 - u.determined), b = iv.value * (1.0 + u.determined);
    iv.lower = std::min(a, b), iv.upper = std::max(a, b);
  }
}

// A point clearly below the optimum (by more than the search was asked to resolve) at the design's scale: the
// search stopped before the minimum, and the intervals describe a slope, not a minimum. Every parameter such a
// point moves by half a design step or more is not determined: the cost still falls along it.
void mark_slopes(const Objective& obj, const LocalSamples& s, double h, CalibrationResult& out) {
  const double best = obj.best_cost();
  const std::vector<std::string>& names = obj.names();
  const std::vector<std::size_t> slopes = slope_points(s.u, s.costs, best, out.interval_threshold, h);
  if (slopes.empty()) return;
  const std::size_t lowest = *std::min_element(slopes.begin(), slopes.end(),
                                               [&](std::size_t a, std::size_t b) { return s.costs[a] < s.costs[b]; });
  std::string where;
  for (std::size_t k = 0; k < names.size(); ++k) where += fmt::format(" {} {:+.3g} %", names[k], 100.0 * s.u[lowest][k]);
  spdlog::warn("the fitted point is not a minimum: {:.3g} % lower cost at{} from it; the search stopped before the "
               "minimum (raise max_evaluations, or restart from the lower point with --start)",
               100.0 * (1.0 - s.costs[lowest] / best), where);
  for (std::size_t j : slopes)
    for (std::size_t k = 0; k < names.size(); ++k) {
      ParameterInterval& iv = out.intervals[k];
      if (!moves_on_design_scale(s.u[j], k, h) || iv.verdict == Determination::not_determined) continue;
      iv.reason = fmt::format("the cost still falls along it ({:.3g} % lower at {} {:+.3g} %): the search stopped "
                              "on a slope; by its interval alone {} ({})",
                              100.0 * (1.0 - s.costs[j] / best), iv.name, 100.0 * s.u[j][k], to_string(iv.verdict),
                              iv.reason);
      iv.verdict = Determination::not_determined;
    }
}
}  // namespace

bool moves_on_design_scale(const std::vector<double>& u, std::size_t k, double h) { return std::abs(u[k]) >= 0.5 * h; }

std::vector<std::size_t> slope_points(const std::vector<std::vector<double>>& u, const std::vector<double>& costs,
                                      double best, double threshold, double h) {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < costs.size(); ++j) {
    if (!(costs[j] < best - threshold)) continue;
    for (std::size_t k = 0; k < u[j].size(); ++k)
      if (moves_on_design_scale(u[j], k, h)) {
        out.push_back(j);
        break;
      }
  }
  return out;
}

double replicate_level(const CostNoise& replicate, const CostNoise& optimum_noise) {
  return prediction_bound(replicate.cost, std::max(replicate.sd, optimum_noise.sd), replicate.samples.size());
}

void assess_uncertainty(Objective& obj, const CalibrationSpec& spec, CalibrationResult& out) {
  const std::vector<double>& x = obj.best_x();
  const double h = spec.uncertainty.design_step;
  LocalSamples s{x, {}, {}};
  sample_around(obj, spec, s, out);
  add_logged_neighbours(obj, h, s);
  out.replicate = obj.replicate_distances(int(out.optimum_noise->samples.size()) - 1);
  const double level = replicate_level(*out.replicate, *out.optimum_noise);
  out.within_replicate = obj.best_cost() <= level;
  spdlog::info("replicate level at the optimum {:.3g} MPa (distances of its realisations {:.3g} +- {:.3g} MPa): the "
               "best cost {:.3g} MPa is {}", level * 1e-6, out.replicate->cost * 1e-6, out.replicate->sd * 1e-6,
               obj.best_cost() * 1e-6, out.within_replicate ? "within it" : "above it");
  const double tolerance = spec.ftol_rel * obj.best_cost(), replicate = level - obj.best_cost();
  out.interval_threshold = std::max({out.optimum_noise->threshold(), tolerance, replicate});
  out.interval_threshold_source =
      out.interval_threshold == replicate
          ? "the replicate level less the cost: moves within it give curves no further from the measured one than "
            "a realisation of the fitted model may be"
      : out.interval_threshold == tolerance
          ? "ftol_rel x the cost: the search stops once its points agree within it, so where it stops along a flat "
            "direction is known no better"
          : "the noise threshold";
  spdlog::info("the intervals bound a cost rise of {:.3g} MPa ({}; the noise threshold is {:.3g} MPa, ftol_rel x the "
               "cost {:.3g} MPa, the replicate level less the cost {:.3g} MPa)", out.interval_threshold * 1e-6,
               out.interval_threshold_source, out.optimum_noise->threshold() * 1e-6, tolerance * 1e-6,
               replicate * 1e-6);
  out.intervals = parameter_intervals(obj.names(), x, s.u, s.costs, out.interval_threshold, spec.uncertainty);
  out.design_step = h;
  check_valleys(obj, spec, s, out);
  mark_slopes(obj, s, h, out);
  for (const ParameterInterval& iv : out.intervals)
    spdlog::info("{} = {:.6g}: {} ({})", iv.name, iv.value, to_string(iv.verdict), iv.reason);
}

namespace {
// Whether value v of parameter k lies within the best's interval (within 5 % of the best where none was assessed).
bool within_interval(const CalibrationResult& out, const std::vector<double>& best, std::size_t k, double v) {
  if (k >= out.intervals.size()) return std::abs(v / best[k] - 1.0) <= 0.05;
  const ParameterInterval& iv = out.intervals[k];
  return (!iv.lower || v >= *iv.lower) && (!iv.upper || v <= *iv.upper);
}
}  // namespace

void judge_starts(const std::vector<double>& best, double best_cost, CalibrationResult& out) {
  out.starts_agree = true;
  std::vector<std::string> elsewhere(best.size());  // per parameter: the other starts' values outside its interval
  int dismissed = 0;
  // How much of the best's cost a valley closer to the truth could account for: its excess over the replicate
  // level (0 within it; without an assessment no start is dismissed).
  const double excess =
      out.replicate ? std::max(0.0, best_cost - replicate_level(*out.replicate, *out.optimum_noise)) : HUGE_VAL;
  for (StartResult& s : out.starts) {
    s.agrees = true;
    for (std::size_t k = 0; k < best.size(); ++k) s.agrees = s.agrees && within_interval(out, best, k, s.fitted[k]);
    out.starts_agree = out.starts_agree && s.agrees;
    // The excess also bounds how far the rival's search may have stopped short of its own valley's floor. A start
    // whose floor lies above the best's cost even then (rival - excess > best + excess, and the intervals'
    // threshold) found a false valley, which says nothing about the best's. A best far above the level may itself
    // be in one: its rivals within twice its excess keep their say.
    s.dismissed = !s.agrees && s.cost > best_cost + 2.0 * excess + out.interval_threshold;
    dismissed += s.dismissed;
    if (s.agrees || s.dismissed) continue;
    for (std::size_t k = 0; k < best.size(); ++k)
      if (!within_interval(out, best, k, s.fitted[k]))
        elsewhere[k] += fmt::format("{}{:.4g}", elsewhere[k].empty() ? "" : ", ", s.fitted[k]);
  }
  for (std::size_t k = 0; k < out.intervals.size() && k < best.size(); ++k) {
    if (elsewhere[k].empty()) continue;
    ParameterInterval& iv = out.intervals[k];
    iv.reason = fmt::format("another start ended at {} (this one at {:.4g}): the cost has more than one valley "
                            "along it; by its interval alone {} ({})",
                            elsewhere[k], iv.value, to_string(iv.verdict), iv.reason);
    iv.verdict = Determination::not_determined;
    spdlog::info("{} = {:.6g}: {} ({})", iv.name, iv.value, to_string(iv.verdict), iv.reason);
  }
  if (out.starts.size() > 1 && !out.starts_agree)
    spdlog::warn("the {} starts of step 2 do not agree: some ended outside the best optimum's intervals (report.md, "
                 "\"Starts\"); the cost has more than one valley within the bounds{}", out.starts.size(),
                 dismissed ? fmt::format("; {} of them costlier than the best by more than twice its excess over "
                                         "the replicate level, a false valley that leaves the verdicts alone", dismissed)
                           : "");
}

}  // namespace aerobpm
