#include "calibrate/space_mapping.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "calibrate/cost.hpp"
#include "calibrate/objective.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A branch's values at the grid's nodes (ascending strain), by the cost's rules (cost.hpp).
void append_nodes(std::vector<double>& out, const CurveBranch& b, bool unloading, double end, std::size_t points) {
  for (std::size_t j = 0; j < points; ++j)
    out.push_back(branch_value(b, end * double(j) / double(points - 1), unloading));
}

// Both branches' node values: loading, then unloading.
std::vector<double> nodes(const Curve& c, double end, std::size_t points) {
  std::vector<double> v;
  append_nodes(v, c.load, false, end, points);
  append_nodes(v, c.unload, true, end, points);
  return v;
}

// A coarse calibration's search: the configured one for the first (from the user's start), one local search from
// the last point for the others (their corrections move the optimum a little, not across the box); no assessment,
// and the fine calibration's modulus window taken whole.
CalibrationSpec coarse_spec(const CalibrationSpec& spec, const ModulusWindow& window, int k) {
  CalibrationSpec s = spec;
  s.assess_uncertainty = false;
  s.posterior_runs = 0;
  s.window = window;
  s.linearity_tolerance = 0.0;
  s.max_consistency_rounds = 0;  // every coarse calibration keeps step 1's E_b (or its tie), as its points do
  if (k > 0) s.global_points = 0, s.starts = 1, s.loading_first = false, s.restarts = 0;
  if (k > 0) s.method = SearchMethod::nelder_mead;
  return s;
}

// Every number of a correction, shortest round-trip form: a coarse log's fingerprint holds its correction's.
std::string correction_text(const CurveCorrection& c) {
  std::string text = fmt::format("{} {}\n", c.points, c.end);
  for (double x : c.x0) text += fmt::format("{} ", x);
  for (double v : c.offset) text += fmt::format("{} ", v);
  for (const auto& s : c.slopes)
    for (double v : s) text += fmt::format("{} ", v);
  return text;
}

// A coarse log, opened on every rank; the root replaces a file of another fingerprint (an earlier run's correction:
// derived data, which the fine log's own fingerprint already tied to this calibration).
EvaluationLog coarse_log(const CoarseModel& coarse, const std::string& name, const std::string& extra,
                         const Ranks& ranks) {
  const std::string path = (std::filesystem::path(coarse.log_folder) / name).string();
  const std::string fp = fingerprint(coarse.fingerprint + extra);
  ranks.on_root([&] {
    std::ifstream in(path);
    std::string first;
    if (in && std::getline(in, first) && first.find(fp) == std::string::npos) {
      in.close();
      std::filesystem::remove(path);
    }
  });
  return EvaluationLog(path, fp, coarse.columns, {}, ranks);
}

struct CoarseFit {
  std::vector<double> x;
  double cost = 0.0, seconds = 0.0;
  double reference_youngs = 0.0;  // step 1's E_b: the reference of every coarse calibration's ties
  int evaluations = 0;
};

CoarseFit calibrate_coarse(const CalibrationProblem& fine, const CalibrationSpec& spec,
                           std::shared_ptr<const CurveCorrection> correction, const std::vector<double>& from,
                           const std::vector<std::size_t>& fit, int k, const Ranks& ranks) {
  const auto t0 = Clock::now();
  const CoarseModel& coarse = *fine.coarse;
  CalibrationProblem p{fine.measured, coarse.specimens, fine.model, coarse.compression, {}, {}, correction};
  for (std::size_t j = 0; j < fit.size(); ++j) set_parameter(p.model.bond_law, fit[j], from[j]);
  EvaluationLog log =
      coarse_log(coarse, fmt::format("coarse_{}.csv", k), correction ? correction_text(*correction) : "", ranks);
  spdlog::info("space mapping {}: the coarse model ({} specimen(s), punch {} mm/s) against the measured curve{}", k,
               coarse.specimens.size(), coarse.compression.punch_speed * 1e3,
               correction ? ", corrected towards the fine model" : "");
  const CalibrationResult r = calibrate(p, spec, log, ranks);
  if (r.fitted.size() != fit.size() || !std::isfinite(r.best_cost.total()))
    throw std::runtime_error(fmt::format("calibrate: space mapping's coarse calibration {} found no finite cost "
                                         "(its log: {})", k, log.path()));
  return {r.fitted, r.best_cost.total(), seconds_since(t0), r.elastic_bond_youngs, r.evaluations};
}

// x and x moved in each coordinate by its step: jacobian_step x |x_i| (or x the box's side where x_i is near 0),
// up, or down where the box has no room above; at most half the room on the side with more.
std::vector<std::vector<double>> moved_points(const std::vector<double>& x, const CoarseModel& coarse,
                                              const CalibrationSpec& spec, std::vector<double>& steps) {
  std::vector<std::vector<double>> points = {x};
  steps.assign(x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lo = spec.lower.empty() ? -HUGE_VAL : spec.lower[i], hi = spec.upper.empty() ? HUGE_VAL : spec.upper[i];
    const double side = std::isfinite(hi - lo) ? hi - lo : 1.0;
    double h = coarse.spec.jacobian_step * std::max(std::abs(x[i]), 1e-3 * side);
    if (x[i] + h > hi) h = x[i] - h >= lo ? -h : (hi - x[i] > x[i] - lo ? 0.5 * (hi - x[i]) : -0.5 * (x[i] - lo));
    if (!(h != 0.0))
      throw std::runtime_error(fmt::format("calibrate: space mapping cannot move parameter {} from {} inside its "
                                           "bounds [{}, {}]", i + 1, x[i], lo, hi));
    steps[i] = h;
    std::vector<double> v = x;
    v[i] += h;
    points.push_back(std::move(v));
  }
  return points;
}

// Relative to |from|, or to 1e-3 of the box's side where from is near 0.
double largest_relative_move(const std::vector<double>& from, const std::vector<double>& to,
                             const CalibrationSpec& spec) {
  double m = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) {
    const double side = spec.lower.empty() || spec.upper.empty() ? 1.0 : spec.upper[k] - spec.lower[k];
    m = std::max(m, std::abs(to[k] - from[k]) / std::max(std::abs(from[k]), 1e-3 * side));
  }
  return m;
}

double largest_strain(const Curve& c) {
  double end = 0.0;
  for (const CurveBranch* b : {&c.load, &c.unload})
    for (double e : b->strain) end = std::max(end, e);
  return end;
}
}  // namespace

CalibrationSpec refinement_spec(const CalibrationSpec& spec, const CoarseModel& coarse) {
  CalibrationSpec s = spec;
  s.global_points = 0, s.starts = 1, s.loading_first = false, s.restarts = 0;
  s.max_evaluations = coarse.spec.refine_evaluations;
  s.initial_step = coarse.spec.refine_step;
  s.method = SearchMethod::nelder_mead;
  return s;
}

Curve CurveCorrection::apply(const Curve& c, const std::vector<double>& x) const {
  if (x.size() != x0.size())
    throw std::logic_error(fmt::format("CurveCorrection: {} parameters for a correction of {}", x.size(), x0.size()));
  std::vector<double> v = nodes(c, end, points);
  for (std::size_t j = 0; j < v.size(); ++j) {
    v[j] += offset[j];
    for (std::size_t i = 0; i < slopes.size(); ++i) v[j] += slopes[i][j] * (x[i] - x0[i]);
  }
  Curve out;
  for (std::size_t j = 0; j < points; ++j) {
    const double e = end * double(j) / double(points - 1);
    out.load.strain.push_back(e), out.load.stress.push_back(v[j]);
    // Unloading branches run in the order of travel: from the largest strain down.
    const std::size_t back = points - 1 - j;
    out.unload.strain.push_back(end * double(back) / double(points - 1));
    out.unload.stress.push_back(v[points + back]);
  }
  if (!unloading) out.unload = {};
  return out;
}

CurveCorrection first_order_correction(const std::vector<double>& x0, const std::vector<double>& steps,
                                       const Curve& fine, const Curve& coarse, const std::vector<Curve>& fine_moved,
                                       const std::vector<Curve>& coarse_moved, double end, std::size_t points,
                                       bool unloading) {
  CurveCorrection c;
  c.x0 = x0, c.points = points, c.end = end, c.unloading = unloading;
  const std::vector<double> f = nodes(fine, end, points), g = nodes(coarse, end, points);
  for (std::size_t j = 0; j < f.size(); ++j) c.offset.push_back(f[j] - g[j]);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const std::vector<double> fi = nodes(fine_moved[i], end, points), gi = nodes(coarse_moved[i], end, points);
    std::vector<double> s(f.size());
    for (std::size_t j = 0; j < f.size(); ++j) s[j] = ((fi[j] - f[j]) - (gi[j] - g[j])) / steps[i];
    c.slopes.push_back(std::move(s));
  }
  return c;
}

std::vector<double> space_mapped_start(const CalibrationProblem& fine_problem, const CalibrationSpec& spec,
                                       Objective& fine, const std::vector<double>& x0, const ModulusWindow& window,
                                       double measured_modulus, const Ranks& ranks, CalibrationResult& out) {
  const CoarseModel& coarse = *fine_problem.coarse;
  const double end = largest_strain(fine_problem.measured.curve);
  const CalibrationSpec points_spec = coarse_spec(spec, window, 1);
  std::vector<double> from = x0, best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::shared_ptr<const CurveCorrection> correction;
  int fine_index = 0;
  for (int k = 0; k < coarse.spec.max_iterations; ++k) {
    const CoarseFit c = calibrate_coarse(fine_problem, coarse_spec(spec, window, k), correction, from, fine.fit(), k,
                                         ranks);
    MappingStep step;
    step.x = c.x, step.coarse_cost = c.cost, step.coarse_evaluations = c.evaluations, step.coarse_seconds = c.seconds;
    if (k > 0) step.moved = largest_relative_move(from, c.x, spec);
    if (k > 0 && step.moved < coarse.spec.xtol_rel) {  // x_k is x_{k-1} to within the tolerance
      out.mapping.push_back(step);
      out.mapping_converged = true;
      spdlog::info("space mapping {}:{} moved by {:.3g} % at most: converged", k, fine.params_text(c.x),
                   100.0 * step.moved);
      break;
    }
    // The last step's point is only a candidate for the refinement's start: its cost, not its slopes.
    const bool last = k + 1 == coarse.spec.max_iterations;
    const auto t0 = Clock::now();
    std::vector<double> steps;
    const std::vector<std::vector<double>> points =
        last ? std::vector<std::vector<double>>{c.x} : moved_points(c.x, coarse, spec, steps);
    std::vector<PointCurves> f = fine.curves_at(points, std::string(kMappingStage), fine_index + 1);
    fine_index += int(points.size());
    step.fine_cost = fine.cost_at(c.x, std::string(kMappingStage), fine_index).terms.total();  // logged just now
    step.fine_runs = int(points.size());
    step.fine_seconds = seconds_since(t0);
    spdlog::info("space mapping {}:{} coarse cost {:.5g} MPa ({} evaluations), fine cost {:.5g} MPa", k,
                 fine.params_text(c.x), c.cost * 1e-6, c.evaluations, step.fine_cost * 1e-6);
    if (!std::isfinite(step.fine_cost))
      throw std::runtime_error(fmt::format("calibrate: space mapping's fine cost at{} is not finite",
                                           fine.params_text(c.x)));
    if (best.empty() || step.fine_cost < best_cost) best = c.x, best_cost = step.fine_cost;
    out.mapping.push_back(step);
    if (last) break;
    // The coarse curves of the slopes, tied as the next coarse calibration ties them: its start law x_k at step 1's
    // E_b (every coarse calibration's step 1 is the same: the same curve, window and specimens).
    CalibrationProblem points_problem{fine_problem.measured, coarse.specimens, fine_problem.model,
                                      coarse.compression, {}, {}, {}};
    for (std::size_t j = 0; j < c.x.size(); ++j) set_parameter(points_problem.model.bond_law, fine.fit()[j], c.x[j]);
    points_problem.model.bond_youngs = c.reference_youngs;
    EvaluationLog points_log = coarse_log(coarse, fmt::format("coarse_points_{}.csv", k), fine.params_text(c.x), ranks);
    Objective points_eval(points_problem, points_spec, points_log, ranks, points_problem.model);
    if (fine.tied()) points_eval.tie_modulus(measured_modulus, window);
    std::vector<PointCurves> g = points_eval.curves_at(points, std::string(kMappingStage), 1);
    std::vector<Curve> fine_moved, coarse_moved;
    for (std::size_t i = 1; i < points.size(); ++i)
      fine_moved.push_back(std::move(f[i].front())), coarse_moved.push_back(std::move(g[i].front()));
    correction = std::make_shared<const CurveCorrection>(
        first_order_correction(c.x, steps, f[0].front(), g[0].front(), fine_moved, coarse_moved, end, spec.cost_grid,
                               !fine_problem.measured.curve.unload.empty()));
    from = c.x;
  }
  return best;
}

}  // namespace aerobpm
