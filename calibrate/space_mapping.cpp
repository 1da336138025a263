#include "calibrate/space_mapping.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "calibrate/objective.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A coarse calibration's search: the configured one for the first (from the user's start), one local search from
// the last point for the others (their targets differ by a correction, not by where the optimum is); no
// assessment, and the fine calibration's modulus window taken whole (the corrected curve need not be linear
// where the measured one is).
CalibrationSpec coarse_spec(const CalibrationSpec& spec, const ModulusWindow& window, int k) {
  CalibrationSpec s = spec;
  s.assess_uncertainty = false;
  s.posterior_runs = 0;
  s.window = window;
  s.linearity_tolerance = 0.0;
  if (k > 0) s.global_points = 0, s.starts = 1, s.loading_first = false, s.restarts = 0;
  return s;
}

// Every number of a curve, shortest round-trip form: a coarse log's fingerprint holds its target's.
std::string curve_text(const Curve& c) {
  std::string text;
  for (const CurveBranch* b : {&c.load, &c.unload})
    for (std::size_t i = 0; i < b->size(); ++i) text += fmt::format("{} {}\n", b->strain[i], b->stress[i]);
  return text;
}

struct CoarseFit {
  std::vector<double> x;
  Curve curve;  // the coarse model's at x
  double cost = 0.0, seconds = 0.0;
  int evaluations = 0;
};

CoarseFit calibrate_coarse(const CalibrationProblem& fine, const CalibrationSpec& spec, MeasuredCurve target,
                           const std::vector<double>& from, const std::vector<std::size_t>& fit, int k,
                           const Ranks& ranks) {
  const auto t0 = Clock::now();
  const CoarseModel& coarse = *fine.coarse;
  CalibrationProblem p{std::move(target), coarse.specimens, fine.model, coarse.compression, {}, {}};
  for (std::size_t j = 0; j < fit.size(); ++j) set_parameter(p.model.bond_law, fit[j], from[j]);
  const std::string path = (std::filesystem::path(coarse.log_folder) / fmt::format("coarse_{}.csv", k)).string();
  ranks.on_root([&] { std::filesystem::create_directories(coarse.log_folder); });
  EvaluationLog log(path, fingerprint(coarse.fingerprint + curve_text(p.measured.curve)), coarse.columns, {}, ranks);
  spdlog::info("space mapping {}: the coarse model ({} specimen(s), punch {} mm/s) against {}", k,
               coarse.specimens.size(), coarse.compression.punch_speed * 1e3,
               k == 0 ? "the measured curve" : "the measured curve corrected by the fine one");
  CalibrationResult r = calibrate(p, spec, log, ranks);
  return {std::move(r.fitted), std::move(r.fitted_curve), r.best_cost.total(), seconds_since(t0), r.evaluations};
}

// The fine curve at x and its cost; a point the log holds is run again for its curve (the log keeps costs only).
Curve fine_curve(Objective& fine, const std::vector<double>& x, int index, double& cost) {
  Objective::Cost c = fine.cost_at(x, std::string(kMappingStage), index);
  cost = c.terms.total();
  if (c.ran) return std::move(c.run.mean);
  return std::move(fine.curves_at({x}, std::string(kMappingStage), index).front().front());
}

double largest_relative_move(const std::vector<double>& from, const std::vector<double>& to) {
  double m = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) m = std::max(m, std::abs(to[k] - from[k]) / std::abs(from[k]));
  return m;
}
}  // namespace

CalibrationSpec refinement_spec(const CalibrationSpec& spec, const CoarseModel& coarse) {
  CalibrationSpec s = spec;
  s.global_points = 0, s.starts = 1, s.loading_first = false, s.restarts = 0;
  s.max_evaluations = coarse.spec.refine_evaluations;
  s.initial_step = coarse.spec.refine_step;
  return s;
}

MeasuredCurve corrected_target(const MeasuredCurve& m, const Curve& fine, const Curve& coarse,
                               std::size_t grid_points) {
  MeasuredCurve t = m;
  double end = 0.0;
  for (const CurveBranch* b : {&m.curve.load, &m.curve.unload})
    for (double e : b->strain) end = std::max(end, e);
  const auto corrected = [&](bool unloading) {
    const auto branch = [unloading](const Curve& c) -> const CurveBranch& { return unloading ? c.unload : c.load; };
    CurveBranch b;
    for (std::size_t i = 0; i < grid_points; ++i) {
      // Unloading branches run in the order of travel: from the largest strain down.
      const std::size_t node = unloading ? grid_points - 1 - i : i;
      const double e = end * double(node) / double(grid_points - 1);
      b.strain.push_back(e);
      b.stress.push_back(branch_value(branch(m.curve), e, unloading) -
                         (branch_value(branch(fine), e, unloading) - branch_value(branch(coarse), e, unloading)));
    }
    return b;
  };
  t.curve.load = corrected(false);
  if (!m.curve.unload.empty()) t.curve.unload = corrected(true);
  t.path = m.path + " (corrected by the fine model)";
  return t;
}

std::vector<double> space_mapped_start(const CalibrationProblem& fine_problem, const CalibrationSpec& spec,
                                       Objective& fine, const std::vector<double>& x0, const ModulusWindow& window,
                                       const Ranks& ranks, CalibrationResult& out) {
  const CoarseModel& coarse = *fine_problem.coarse;
  std::vector<double> from = x0, best;
  double best_cost = std::numeric_limits<double>::infinity();
  MeasuredCurve target = fine_problem.measured;
  for (int k = 0; k < coarse.spec.max_iterations; ++k) {
    CoarseFit c = calibrate_coarse(fine_problem, coarse_spec(spec, window, k), target, from, fine.fit(), k, ranks);
    MappingStep step;
    step.x = c.x, step.coarse_cost = c.cost, step.coarse_evaluations = c.evaluations, step.coarse_seconds = c.seconds;
    if (k > 0) step.moved = largest_relative_move(from, c.x);
    if (k > 0 && step.moved < coarse.spec.xtol_rel) {  // x_k is x_{k-1}, whose fine cost is known
      out.mapping.push_back(step);
      out.mapping_converged = true;
      spdlog::info("space mapping {}:{} moved by {:.3g} % at most: converged", k, fine.params_text(c.x),
                   100.0 * step.moved);
      break;
    }
    const auto t0 = Clock::now();
    const Curve f = fine_curve(fine, c.x, k + 1, step.fine_cost);
    step.fine_seconds = seconds_since(t0);
    spdlog::info("space mapping {}:{} coarse cost {:.5g} MPa ({} evaluations), fine cost {:.5g} MPa", k,
                 fine.params_text(c.x), c.cost * 1e-6, c.evaluations, step.fine_cost * 1e-6);
    if (step.fine_cost < best_cost) best = c.x, best_cost = step.fine_cost;
    target = corrected_target(fine_problem.measured, f, c.curve, spec.cost_grid);
    from = c.x;
    out.mapping.push_back(std::move(step));
  }
  return best;
}

}  // namespace aerobpm
