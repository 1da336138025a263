#include "calibrate/calibration.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "calibrate/assessment.hpp"
#include "calibrate/global_design.hpp"
#include "calibrate/nlopt_call.hpp"
#include "calibrate/objective.hpp"
#include "calibrate/posterior_stage.hpp"
#include "calibrate/space_mapping.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The scene of step 1 and of its check: loading only, to just past the window, slower than the full runs. Step 1
// proper runs linear elastic bonds without particle contacts; the check runs the model as it is, since bonds that
// yield inside the window, and the contacts of the particles they release, are what it checks.
struct ModulusScene {
  ModelSpec model;
  CompressionSpec compression;
};
ModulusScene modulus_scene(const CalibrationProblem& p, const CalibrationSpec& spec, const ModelSpec& model,
                           const ModulusWindow& window, bool elastic) {
  ModulusScene s{model, window_compression(p.compression, window)};
  if (elastic) {
    s.model.bond_law = LinearElasticLaw{};
    s.model.effects.particle_contacts = s.model.effects.rolling_resistance = s.model.effects.tensile_breakage = false;
  }
  s.compression.punch_speed *= spec.modulus_speed_ratio;
  // The slow start at its ratio alone, below the floor too: these runs are short, and the slope is what they are
  // for (the floor trades a little of it for the steps of whole runs).
  s.compression.slow_min_speed = 0.0;
  return s;
}

// The simulated modulus of `model` in the window, from the log under `stage` when it holds it.
double simulated_modulus(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log,
                         const ModelSpec& model, const ModulusWindow& window, const std::string& stage, int index,
                         const Ranks& ranks) {
  const std::vector<double> key = log_key(model);
  if (auto logged = log.find(stage, key)) return logged->cost;
  const auto t0 = Clock::now();
  const ModulusScene s = modulus_scene(p, spec, model, window, stage == "modulus");
  const double e_sim =
      youngs_modulus(run_compression_ensemble(p.specimens, s.model, s.compression, Progress::silent(), ranks).mean,
                     window);
  log.append({stage, index, key, e_sim, 0.0, 0.0, seconds_since(t0)});
  return e_sim;
}

// Step 1. Linear elastic bonds: E_sim is proportional to E_b, so one run and one check usually suffice.
void fit_modulus(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log, ModelSpec& model,
                 const Ranks& ranks, CalibrationResult& out) {
  const double target = out.measured_modulus;
  for (int run = 1; run <= spec.max_modulus_runs; ++run) {
    const double e_sim = simulated_modulus(p, spec, log, model, out.modulus_window, "modulus", run, ranks);
    out.modulus_runs = run;
    out.simulated_modulus = e_sim;
    spdlog::info("step 1, run {}: E_b = {:.6g} MPa gives E = {:.6g} MPa (measured {:.6g} MPa, {:+.2f} %)", run,
                 model.bond_youngs * 1e-6, e_sim * 1e-6, target * 1e-6, 100.0 * (e_sim / target - 1.0));
    if (std::abs(e_sim / target - 1.0) <= spec.modulus_tolerance) return;
    if (run == spec.max_modulus_runs) break;
    model.bond_youngs *= target / e_sim;
  }
  spdlog::warn("step 1: the modulus is still {:+.2f} % off after {} runs", 100.0 * (out.simulated_modulus / target - 1.0),
               spec.max_modulus_runs);
}

std::string format_vector(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += fmt::format(" {:.6g}", x);
  return out;
}

// Each coordinate's initial step: rel x, signed, like fminsearch.
std::vector<double> simplex_step(const std::vector<double>& x, double rel) {
  std::vector<double> step(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) step[k] = rel * x[k];
  return step;
}

// NLopt's Nelder-Mead within the spec's bounds and tolerances, stopping at the start's noise threshold too
// (ftol_abs) or after `left` evaluations.
nlopt::opt nelder_mead(std::size_t n, const CalibrationSpec& spec, const std::vector<double>& step, int left,
                       const CalibrationResult& out) {
  nlopt::opt opt(nlopt::LN_NELDERMEAD, unsigned(n));
  if (!spec.lower.empty()) opt.set_lower_bounds(spec.lower);
  if (!spec.upper.empty()) opt.set_upper_bounds(spec.upper);
  opt.set_initial_step(step);
  opt.set_xtol_rel(spec.xtol_rel);
  opt.set_ftol_rel(spec.ftol_rel);
  if (out.start_noise) opt.set_ftol_abs(out.start_noise->threshold());
  opt.set_maxeval(left);
  return opt;
}

// Step 2: the simplex from x, restarted from its best point while a restart still lowers the cost (by ftol_rel),
// within what is left of the budget. x ends at the best point.
void run_simplex(Objective& obj, const CalibrationSpec& spec, std::vector<double>& x, CalibrationResult& out) {
  const std::size_t n = x.size();
  for (int round = 0; round <= spec.restarts; ++round) {
    const double before = obj.best_cost();
    const int left = obj.max_evaluations() - obj.evaluations();
    if (left <= int(n) + 1) break;
    const std::vector<double> step = simplex_step(x, round == 0 ? spec.initial_step : spec.restart_step);
    obj.prefetch(obj.simplex_guesses(x, step));
    nlopt::opt opt = nelder_mead(n, spec, step, left, out);
    NloptCall call(opt, [&obj](const std::vector<double>& p) { return obj(p); });
    double best = 0.0;
    try {
      out.stop_reason = nlopt_stop_reason(int(call.optimize(opt, x, best)));
    } catch (const nlopt::roundoff_limited&) {
      out.stop_reason = "round-off limited";
    } catch (const std::invalid_argument& e) {  // NLopt's own checks: the config's checks should have caught it
      throw std::runtime_error(fmt::format("NLopt refused the simplex ({}): start{}, initial step{}", e.what(),
                                           format_vector(x), format_vector(step)));
    }
    x = obj.best_x();
    if (round > 0) out.stop_reason += fmt::format(" after {} restart(s)", round);
    if (round > 0 && !(obj.best_cost() < before * (1.0 - spec.ftol_rel))) break;  // the restart found nothing better
    if (round < spec.restarts)
      spdlog::info("step 2: simplex stopped ({}); restarting from the best point", out.stop_reason);
  }
}

// The objective as a method of optimizer.hpp sees it.
struct ObjectiveSearch final : SearchObjective {
  Objective& obj;
  explicit ObjectiveSearch(Objective& o) : obj(o) {}
  double cost(const std::vector<double>& x) override { return obj(x); }
  void ahead(const std::vector<std::vector<double>>& xs) override { obj.prefetch(xs); }
  int evaluations() const override { return obj.evaluations(); }
};

// Step 2 from x by a method other than Nelder-Mead. x ends at the best point.
void run_search(Objective& obj, const CalibrationSpec& spec, std::vector<double>& x, CalibrationResult& out) {
  SearchSpec s;
  s.method = spec.method;
  s.lower = spec.lower, s.upper = spec.upper;
  s.max_evaluations = obj.max_evaluations();
  s.ftol_rel = spec.ftol_rel, s.xtol = spec.xtol_rel;
  if (out.start_noise) s.ftol_abs = out.start_noise->threshold();
  s.initial_step = spec.initial_step, s.population = spec.population, s.sigma0 = spec.sigma0;
  s.seed = spec.global_seed;
  ObjectiveSearch objective(obj);
  const SearchResult r = search(objective, x, s);
  out.stop_reason = r.generations > 0 ? fmt::format("{} after {} generations", r.stop_reason, r.generations)
                                      : r.stop_reason;
  x = obj.best_x();
}

// Step 2 from x by the configured method.
void run_step2(Objective& obj, const CalibrationSpec& spec, std::vector<double>& x, CalibrationResult& out) {
  if (spec.method == SearchMethod::nelder_mead)
    run_simplex(obj, spec, x, out);
  else
    run_search(obj, spec, x, out);
}

// The check of step 1: the fitted law's own modulus in the window (its bonds may yield there; step 1's are
// elastic). When it misses the measured one by more than modulus_tolerance, E_b is rescaled (the modulus is
// proportional to E_b for a law of strains) and step 2 runs again from the fitted point, until the two agree.
// Each round of step 2 has the budget of a start (per_start). A round is kept only if it fits the whole curve
// better than the round before: the rescaling is right when the fitted law is, but a law in a false valley
// (yielding too early, say) has too soft a window, and rescaling E_b to it pulls the fit along the valley in
// which E_b and eps_y trade off, away from the curve (the recovery sweep's point 8: the cost rose from 0.0049
// to 0.0072 and 0.0150 MPa over two rounds, E_b from -4 % to +13 %, docs/calibration.md).
void make_modulus_consistent(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log,
                             Objective& obj, std::vector<double>& x, int per_start, const Ranks& ranks,
                             CalibrationResult& out) {
  const double target = out.measured_modulus;
  for (int round = 1;; ++round) {
    const ModelSpec fitted = obj.model_at(obj.best_x());
    const double e_law = simulated_modulus(p, spec, log, fitted, out.modulus_window, "modulus_check", round, ranks);
    out.law_modulus = e_law;
    const double miss = e_law / target - 1.0;
    spdlog::info("step 1 check {}: the fitted law gives E = {:.6g} MPa at E_b = {:.6g} MPa ({:+.2f} % of the measured)",
                 round, e_law * 1e-6, obj.model().bond_youngs * 1e-6, 100.0 * miss);
    if (std::abs(miss) <= spec.modulus_tolerance) return;
    if (round > spec.max_consistency_rounds) {
      spdlog::warn("step 1: the fitted law's modulus is still {:+.2f} % off the measured after {} more round(s) of "
                   "step 2; E_b is biased by about as much (raise max_consistency_rounds)",
                   100.0 * miss, out.consistency_rounds);
      return;
    }
    const double youngs_before = obj.model().bond_youngs;
    const std::string reason_before = out.stop_reason;
    Objective::Best before = obj.take_best();
    obj.set_max_evaluations(obj.evaluations() + per_start);
    obj.set_bond_youngs(obj.model().bond_youngs * (target / e_law));
    ++out.consistency_rounds;
    spdlog::info("step 1: E_b rescaled to {:.6g} MPa; step 2 again from the fitted point",
                 obj.model().bond_youngs * 1e-6);
    run_step2(obj, spec, x, out);
    if (obj.best_cost() < before.cost) continue;
    spdlog::warn("step 1: with E_b rescaled to {:.6g} MPa step 2 fits the curve worse ({:.5g} MPa against {:.5g} MPa "
                 "at E_b = {:.6g} MPa): that round is undone, and the fitted law's modulus misses the measured one "
                 "by {:+.2f} %; the law may lie in a false valley, or bonds yield inside the modulus window "
                 "(docs/calibration.md, \"Step 1\")",
                 obj.model().bond_youngs * 1e-6, obj.best_cost() * 1e-6, before.cost * 1e-6, youngs_before * 1e-6,
                 100.0 * miss);
    obj.set_bond_youngs(youngs_before);
    obj.restore_best(std::move(before));
    x = obj.best_x();
    out.stop_reason = reason_before;
    out.consistency_undone = true;
    return;
  }
}

// The global phase: the design's costs (logged as "global"), then the points the simplexes start from: the user's
// start, then the best design points.
std::vector<std::vector<double>> global_design_points(const CalibrationSpec& spec, std::size_t n) {
  std::vector<std::vector<double>> points;
  for (const auto& u : latin_hypercube(std::size_t(spec.global_points), n, spec.global_seed))
    points.push_back(map_to_box(u, spec.lower, spec.upper));
  return points;
}

std::vector<std::vector<double>> global_starts(Objective& obj, const CalibrationSpec& spec,
                                               const std::vector<double>& x0, CalibrationResult& out) {
  std::vector<std::pair<double, std::vector<double>>> ranked;
  const auto design = global_design_points(spec, x0.size());
  for (std::size_t j = 0; j < design.size(); ++j) {
    const double cost = obj.extra_cost(design[j], "global", int(j) + 1, int(design.size()));
    ranked.emplace_back(cost, design[j]);
  }
  out.global_evaluations = int(design.size());
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<double>> starts = {x0};
  for (const auto& r : ranked)
    if (int(starts.size()) < spec.starts && r.second != x0) starts.push_back(r.second);
  return starts;
}

// A simplex from each start, each with max_evaluations of its own; the best optimum is kept in obj.
void run_starts(Objective& obj, const CalibrationSpec& spec, const std::vector<std::vector<double>>& starts,
                int per_start, CalibrationResult& out) {
  std::optional<Objective::Best> best;
  std::string best_reason;
  // Every start's first simplex at once: they are independent of each other.
  std::vector<std::vector<double>> batch;
  for (const auto& x : starts) {
    if (spec.method != SearchMethod::nelder_mead) batch.push_back(x);
    else
      for (auto& v : obj.simplex_guesses(x, simplex_step(x, spec.initial_step))) batch.push_back(v);
  }
  obj.prefetch(batch);
  for (std::size_t s = 0; s < starts.size(); ++s) {
    if (starts.size() > 1)
      spdlog::info("step 2, start {}/{}:{}", s + 1, starts.size(), obj.params_text(starts[s]));
    StartResult r;
    r.from = starts[s];
    const int before = obj.evaluations();
    obj.set_max_evaluations(before + per_start);
    std::vector<double> x = starts[s];
    run_step2(obj, spec, x, out);
    r.fitted = obj.best_x(), r.cost = obj.best_cost(), r.stop_reason = out.stop_reason;
    r.evaluations = obj.evaluations() - before;
    // Its first evaluation logged it (none when no budget was left for this start).
    r.from_cost = r.evaluations > 0 ? obj.cost_at(starts[s], "simplex", before + 1).terms.total() : std::nan("");
    out.starts.push_back(r);
    if (!best || obj.best_cost() < best->cost) {
      best = obj.take_best(), best_reason = out.stop_reason;
    } else {
      obj.forget_best();
    }
  }
  obj.restore_best(std::move(*best));
  out.stop_reason = best_reason;
}

int evaluation_budget(const CalibrationSpec& spec, std::size_t n);

// loading_first: the stages before the search over all parameters. Stage 1 fits the parameters that act in the
// loading to the loading branch's part of the cost, those that act only in unloading held at x; stage 2 fits the
// latter alone to the whole curve. Each stage is a search of its own over its parameters (the global phase and
// the starts, the budget per parameter), logged like the last one. Returns x with both stages' results.
std::vector<double> fit_loading_first(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log,
                                      const Ranks& ranks, const Objective& whole, std::vector<double> x,
                                      CalibrationResult& out) {
  std::vector<std::size_t> loading, unloading;  // positions in x
  for (std::size_t k = 0; k < x.size(); ++k)
    (acts_in_unloading(p.model.bond_law, whole.fit()[k]) ? unloading : loading).push_back(k);
  if (loading.empty() || unloading.empty() || !p.compression.unload) return x;
  for (const auto& [stage, on_loading] : {std::pair{&loading, true}, std::pair{&unloading, false}}) {
    CalibrationSpec s = spec;
    s.fit.clear(), s.lower.clear(), s.upper.clear();
    std::vector<double> from;
    for (std::size_t k : *stage) {
      s.fit.push_back(whole.fit()[k]), from.push_back(x[k]);
      if (!spec.lower.empty()) s.lower.push_back(spec.lower[k]);
      if (!spec.upper.empty()) s.upper.push_back(spec.upper[k]);
    }
    Objective obj(p, s, log, ranks, whole.law_at(x));
    if (whole.tied()) obj.tie_modulus(out.measured_modulus, out.modulus_window);
    obj.set_loading_only(on_loading);
    obj.set_max_evaluations(evaluation_budget(s, from.size()));
    spdlog::info("step 2, {}:{} to the {}, the others held at{}", on_loading ? "stage 1" : "stage 2",
                 obj.params_text(from), on_loading ? "loading branch alone" : "whole curve", whole.params_text(x));
    CalibrationResult r;
    r.start_noise = out.start_noise;  // the simplex's threshold
    run_starts(obj, s, global_starts(obj, s, from, r), obj.max_evaluations(), r);
    for (std::size_t j = 0; j < stage->size(); ++j) x[(*stage)[j]] = obj.best_x()[j];
    out.stage_evaluations += obj.evaluations();
  }
  return x;
}

// The measured curve's side of step 1: the part of the configured window where the curve is linear, its modulus
// there; and its area, the cost's scale.
void measure_curve(const CalibrationProblem& p, const CalibrationSpec& spec, CalibrationResult& out) {
  out.configured_window = out.modulus_window = spec.window;
  out.linearity_tolerance = spec.linearity_tolerance;
  out.window_linear = true;
  if (spec.linearity_tolerance > 0.0) {
    const LinearWindow w = linear_window(p.measured.curve, spec.window, spec.linearity_tolerance);
    out.modulus_window = w.window, out.window_linear = w.linear;
    spdlog::info("step 1: the measured curve is linear from {:.3g} % to {:.3g} % strain ({} points{})",
                 100 * w.window.from, 100 * w.window.to, w.points, w.linear ? "" : "; it bends beyond");
  }
  out.measured_modulus = youngs_modulus(p.measured.curve, out.modulus_window);
  out.measured_area = curve_area(p.measured.curve, spec.cost_grid);
}

// Step 2's budget of evaluations per start: the spec's, or 200 per fitted parameter (fminsearch's default).
int evaluation_budget(const CalibrationSpec& spec, std::size_t n) {
  const int budget = spec.max_evaluations > 0 ? spec.max_evaluations : int(200 * n);
  if (budget < int(n) + 2)  // the config reader names the key; this guards other callers
    throw std::invalid_argument(fmt::format("calibrate: max_evaluations {} is below n + 2 = {} for {} parameters",
                                            budget, n + 2, n));
  return budget;
}

// What is known before any cost: the noise points at the start, the global design and the first simplex from
// the start, as one batch.
void prefetch_first_batch(Objective& obj, const CalibrationSpec& spec, const std::vector<double>& x) {
  std::vector<std::vector<double>> batch;
  if (spec.noise_samples > 0) {
    batch = noise_points(x, std::size_t(spec.noise_samples));
    batch.insert(batch.begin(), x);
  }
  for (auto& v : global_design_points(spec, x.size())) batch.push_back(std::move(v));
  if (spec.method == SearchMethod::nelder_mead && !spec.loading_first)  // staged: the last search starts elsewhere
    for (auto& v : obj.simplex_guesses(x, simplex_step(x, spec.initial_step))) batch.push_back(v);
  obj.prefetch(batch);
}

// The cost's noise at the start x: step 2 stops at its threshold.
void measure_start_noise(Objective& obj, const CalibrationSpec& spec, const std::vector<double>& x,
                         CalibrationResult& out) {
  out.start_noise = obj.measure_noise(x, obj.extra_cost(x, "noise", 0, spec.noise_samples), spec.noise_samples);
  spdlog::info("step 2: cost noise at the start {:.3g} MPa (sd over {} realisations): the simplex stops once its "
               "vertices' costs differ by less than {:.3g} MPa",
               out.start_noise->sd * 1e-6, out.start_noise->samples.size(), out.start_noise->threshold() * 1e-6);
}

// The fitted model, its costs and counts into the result, with the curve and the runs at the optimum.
void record_fit(const CalibrationProblem& p, Objective& obj, const Ranks& ranks, CalibrationResult& out) {
  out.fitted = obj.best_x();
  out.model.bond_youngs = obj.youngs_at(obj.best_x());  // tied to the law, or step 1's (or its check's)
  for (std::size_t k = 0; k < obj.fit().size(); ++k)
    set_parameter(out.model.bond_law, obj.fit()[k], obj.best_x()[k]);
  out.start_cost = obj.first_terms();
  out.best_cost = obj.best_terms();
  out.evaluations = obj.evaluations() + out.stage_evaluations;
  out.replayed = obj.replayed();
  Objective::Best best = obj.take_best();
  if (best.in_memory) {
    out.fitted_curve = std::move(best.curve);
    out.fitted_runs = std::move(best.runs);
    out.fitted_joint = std::move(best.joint);
  } else {  // the optimum came from the log: run it once more for the curve and the final states
    EnsembleRun r = run_compression_ensemble(p.specimens, out.model, obj.compression(), Progress::silent(), ranks);
    out.fitted_curve = r.mean;
    out.fitted_runs = std::move(r.runs);
    for (const JointCurve& j : p.joint)
      out.fitted_joint.push_back(std::move(simulate_joint_curve(j, {out.model}, p.specimens, ranks).front()));
  }
}

}  // namespace

std::vector<std::string> log_columns(const BondLaw& law) {
  std::vector<std::string> names = {"bond_youngs_modulus_Pa"};
  for (std::size_t k = 0; k < parameter_count(law); ++k) names.emplace_back(parameter_spec(law, k).key);
  return names;
}

std::vector<std::string> fitted_names(const BondLaw& law, const CalibrationSpec& spec) {
  std::vector<std::string> names;
  for (std::size_t k : fit_indices(law, spec)) names.emplace_back(parameter_spec(law, k).key);
  return names;
}

std::vector<std::vector<double>> first_simplex(const std::vector<double>& x, const std::vector<double>& step,
                                               const std::vector<double>& lower, const std::vector<double>& upper) {
  std::vector<std::vector<double>> vertices = {x};
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double lo = lower.empty() ? -HUGE_VAL : lower[k], hi = upper.empty() ? HUGE_VAL : upper[k];
    const double a = std::abs(step[k]);
    std::vector<double> v = x;
    double& c = v[k];
    c += step[k];
    if (c > hi) c = hi - x[k] > a * 0.1 ? hi : x[k] - a;
    if (c < lo) {
      if (x[k] - lo > a * 0.1) {
        c = lo;
      } else {
        c = x[k] + a;
        if (c > hi) c = 0.5 * ((hi - x[k] > x[k] - lo ? hi : lo) + x[k]);
      }
    }
    vertices.push_back(std::move(v));
  }
  return vertices;
}

std::vector<std::vector<double>> simplex_candidates(const std::vector<double>& x, const std::vector<double>& step,
                                                    const std::vector<double>& lower,
                                                    const std::vector<double>& upper) {
  // Coordinate k's moved value does not depend on the others (its bound rule looks at x[k] only).
  const std::vector<std::vector<double>> vertices = first_simplex(x, step, lower, upper);
  std::vector<std::vector<double>> points = {x};
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t before = points.size();  // every set of the coordinates below k, with k moved too
    for (std::size_t j = 0; j < before; ++j) {
      std::vector<double> v = points[j];
      v[k] = vertices[k + 1][k];
      points.push_back(std::move(v));
    }
  }
  return points;
}

CalibrationResult calibrate(const CalibrationProblem& p, const CalibrationSpec& configured, EvaluationLog& log,
                            const Ranks& ranks) {
  const auto t0 = Clock::now();
  // With a coarse model the configured search runs on it (space_mapping.hpp), and this model only refines.
  const CalibrationSpec spec = p.coarse ? refinement_spec(configured, *p.coarse) : configured;
  CalibrationResult out;
  out.model = p.model;
  measure_curve(p, spec, out);
  if (spec.fit_modulus) fit_modulus(p, spec, log, out.model, ranks, out);
  out.elastic_bond_youngs = out.model.bond_youngs;

  Objective obj(p, spec, log, ranks, out.model);
  if (spec.fit_modulus && spec.modulus_per_law) obj.tie_modulus(out.measured_modulus, out.modulus_window);
  out.modulus_per_law = obj.tied();
  const std::size_t n = obj.fit().size();
  obj.set_max_evaluations(evaluation_budget(spec, n));
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = parameter(out.model.bond_law, obj.fit()[k]);
  out.names = obj.names();
  out.method = spec.method;
  if (p.coarse)
    x = space_mapped_start(p, configured, obj, x, out.modulus_window, out.measured_modulus, ranks, out);
  out.start = x;
  prefetch_first_batch(obj, spec, x);
  if (spec.noise_samples > 0) measure_start_noise(obj, spec, x, out);
  const int per_start = obj.max_evaluations();
  if (spec.loading_first) x = fit_loading_first(p, spec, log, ranks, obj, x, out);
  run_starts(obj, spec, global_starts(obj, spec, x, out), per_start, out);
  x = obj.best_x();
  if (spec.fit_modulus && !obj.tied() && spec.max_consistency_rounds > 0)
    make_modulus_consistent(p, spec, log, obj, x, per_start, ranks, out);
  if (spec.assess_uncertainty) assess_uncertainty(obj, spec, out);
  judge_starts(obj.best_x(), obj.best_cost(), out);
  record_fit(p, obj, ranks, out);
  if (spec.assess_uncertainty && spec.posterior_runs > 0) out.posterior = assess_posterior(obj, spec, p, out);
  out.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace aerobpm
