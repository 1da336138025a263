#include "calibrate/calibration.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "calibrate/global_design.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A log row's key: E_b and every law parameter, the fitted ones and those held at the model's value, in the
// law's order (the columns of log_columns()).
std::vector<double> log_key(const ModelSpec& model) {
  std::vector<double> key = {model.bond_youngs};
  for (std::size_t k = 0; k < parameter_count(model.bond_law); ++k) key.push_back(parameter(model.bond_law, k));
  return key;
}

std::vector<std::size_t> fit_indices(const BondLaw& law, const CalibrationSpec& spec) {
  if (!spec.fit.empty()) return spec.fit;
  std::vector<std::size_t> all(parameter_count(law));
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  return all;
}

// The scene of step 1 and of its check: loading only, to just past the window, slower than the full runs. Step 1
// proper runs linear elastic bonds without particle contacts; the check runs the model as it is, since bonds that
// yield inside the window, and the contacts of the particles they release, are what it checks.
struct ModulusScene {
  ModelSpec model;
  CompressionSpec compression;
};
ModulusScene modulus_scene(const CalibrationProblem& p, const CalibrationSpec& spec, const ModelSpec& model,
                           const ModulusWindow& window, bool elastic) {
  ModulusScene s{model, p.compression};
  if (elastic) {
    s.model.bond_law = LinearElasticLaw{};
    s.model.effects.particle_contacts = s.model.effects.rolling_resistance = s.model.effects.tensile_breakage = false;
  }
  s.compression.max_strain = window.to + 2.0 * s.compression.strain_spacing;
  s.compression.unload = false;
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

struct Objective {
  const CalibrationProblem* problem = nullptr;
  CompressionSpec compression;  // the problem's, with the spec's unstable_retries
  const CalibrationSpec* spec = nullptr;
  EvaluationLog* log = nullptr;
  const Ranks* ranks = &Ranks::single();
  ModelSpec model;
  std::vector<std::size_t> fit;
  std::vector<std::string> names;
  int evaluations = 0, replayed = 0, max_evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  CostTerms best_terms, first_terms;
  Curve best_curve;
  std::vector<CompressionRun> best_runs;
  bool best_in_memory = false;
  Clock::time_point start = Clock::now();
  double simulated_seconds = 0.0;
  int simulated = 0;
  std::exception_ptr error;  // what stopped the optimiser, if the objective threw
  int noise_index = 0;       // noise evaluations so far (their log index)

  // Costs computed ahead of their request (prefetch()), by log key; cost_at() takes them from here.
  struct Ahead {
    CostTerms terms;
    EnsembleRun run;
    double seconds = 0.0;  // the batch's wall time per evaluation
  };
  std::map<std::vector<double>, Ahead> ahead;

  // The best point of one start, kept while the others run.
  struct Best {
    double cost;
    std::vector<double> x;
    CostTerms terms;
    Curve curve;
    std::vector<CompressionRun> runs;
    bool in_memory;
  };
  Best take_best() {
    Best b{best, best_x, best_terms, std::move(best_curve), std::move(best_runs), best_in_memory};
    forget_best();
    return b;
  }
  void restore_best(Best b) {
    best = b.cost, best_x = std::move(b.x), best_terms = b.terms, best_curve = std::move(b.curve);
    best_runs = std::move(b.runs), best_in_memory = b.in_memory;
  }

  // After E_b changed, or before another start: the best point so far belongs to another cost or another start.
  void forget_best() {
    best = std::numeric_limits<double>::infinity();
    best_in_memory = false;
    best_curve = {}, best_runs.clear();
  }

  // The Eq. 3 cost at x (the fitted parameters), from the log when any curve stage holds it (the simplex, the
  // noise and the design points all evaluate the same cost), else simulated and logged under `stage`.
  struct Cost {
    CostTerms terms;
    bool ran = false;
    std::string logged_as;  // the stage of the log row it came from
    EnsembleRun run;
  };
  ModelSpec model_at(const std::vector<double>& x) const {
    ModelSpec m = model;
    for (std::size_t k = 0; k < fit.size(); ++k) set_parameter(m.bond_law, fit[k], x[k]);
    return m;
  }
  bool logged(const std::vector<double>& key) const {
    for (std::string_view s : kCurveStages)
      if (log->contains(std::string(s), key)) return true;
    return false;
  }

  // Evaluates at once, spread over the ranks as (point, specimen) items, the points of xs that neither the log
  // nor an earlier batch holds. The simplex and the assessment ask for them later, one at a time; cost_at()
  // answers from here and logs them then, so the log's rows and their order are those of one process computing
  // them on request. A point never asked for costs time only: nothing depends on these guesses being right.
  void prefetch(const std::vector<std::vector<double>>& xs) {
    std::vector<ModelSpec> models;
    std::vector<std::vector<double>> keys;
    for (const auto& x : xs) {
      ModelSpec m = model_at(x);
      std::vector<double> key = log_key(m);
      if (logged(key) || ahead.count(key) || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      models.push_back(std::move(m)), keys.push_back(std::move(key));
    }
    if (models.size() < 2 && ranks->size() == 1) return;  // nothing to gain from a batch
    if (models.empty()) return;
    const auto t0 = Clock::now();
    std::vector<EnsembleRun> runs;
    try {
      runs = run_compression_ensembles(problem->specimens, models, compression, *ranks);
    } catch (const std::exception& e) {
      // A batch is only a guess at what comes next: when one of its runs fails, the points are evaluated one by
      // one on request instead, so that every point before the failing one is logged and the error names it.
      spdlog::warn("a batch of {} evaluation(s) computed ahead failed ({}); evaluating them one by one",
                   models.size(), e.what());
      return;
    }
    const double per_point = seconds_since(t0) / double(models.size());
    for (std::size_t j = 0; j < models.size(); ++j) {
      const CostTerms terms = curve_distance(problem->measured.curve, runs[j].mean, spec->cost_grid);
      ahead[keys[j]] = {terms, std::move(runs[j]), per_point};
    }
    spdlog::info("{} evaluation(s) computed ahead, {} run(s) over {} rank(s), {:.1f} s", models.size(),
                 models.size() * problem->specimens.size(), ranks->size(), per_point * double(models.size()));
  }

  // What to evaluate ahead of a simplex from x: every point it may ask for first (simplex_candidates) when that
  // batch takes no more rounds of the ranks than its n + 1 requests one after the other would; otherwise the two
  // it asks for whatever the costs (x and its first vertex).
  std::vector<std::vector<double>> simplex_guesses(const std::vector<double>& x,
                                                   const std::vector<double>& step) const {
    const std::size_t n = x.size(), k = problem->specimens.size(), r = std::size_t(ranks->size());
    const auto rounds = [&](std::size_t items) { return (items + r - 1) / r; };
    if (r > 1 && n < 16 && rounds((std::size_t(1) << n) * k) <= (n + 1) * rounds(k))
      return simplex_candidates(x, step, spec->lower, spec->upper);
    std::vector<std::vector<double>> certain = first_simplex(x, step, spec->lower, spec->upper);
    certain.resize(std::min<std::size_t>(2, certain.size()));
    return certain;
  }

  Cost cost_at(const std::vector<double>& x, const std::string& stage, int index) {
    Cost c;
    const ModelSpec m = model_at(x);
    const std::vector<double> key = log_key(m);
    for (std::string_view s : kCurveStages)
      if (auto logged = log->find(std::string(s), key)) {
        c.terms = {logged->cost_load, logged->cost_unload};
        c.logged_as = s;
        return c;
      }
    double secs = 0.0;
    if (auto a = ahead.find(key); a != ahead.end()) {
      c.run = std::move(a->second.run), c.terms = a->second.terms, secs = a->second.seconds;
      ahead.erase(a);
    } else {
      const auto t0 = Clock::now();
      try {
        c.run = run_compression_ensemble(problem->specimens, m, compression, Progress::silent(), *ranks);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("calibrate: the run of {} evaluation {} at{} (E_b = {:.6g} MPa) "
                                             "failed: {}", stage, index, params_text(x), m.bond_youngs * 1e-6,
                                             e.what()));
      }
      c.terms = curve_distance(problem->measured.curve, c.run.mean, spec->cost_grid);
      secs = seconds_since(t0);
    }
    log->append({stage, index, key, c.terms.total(), c.terms.load, c.terms.unload, secs});
    simulated_seconds += secs, ++simulated, c.ran = true;
    return c;
  }

  std::string params_text(const std::vector<double>& x) const {
    std::string params;
    for (std::size_t k = 0; k < x.size(); ++k) params += fmt::format(" {}={:.6g}", names[k], x[k]);
    return params;
  }

  // A cost outside the simplex (noise, design points): logged, never a candidate for the optimum, so that the
  // fitted point is the simplex's whatever the assessment around it finds.
  double extra_cost(const std::vector<double>& x, const std::string& stage, int index, int of) {
    const Cost c = cost_at(x, stage, index);
    spdlog::info("{} {}/{}{}:{} cost {:.6g} MPa", stage, index, of, c.ran ? "" : " (from the log)", params_text(x),
                 c.terms.total() * 1e-6);
    return c.terms.total();
  }

  double operator()(const std::vector<double>& x) {
    ++evaluations;
    Cost c = cost_at(x, "simplex", evaluations);
    if (c.logged_as == "simplex") ++replayed;
    if (evaluations == 1) first_terms = c.terms;
    if (c.terms.total() < best) {
      best = c.terms.total(), best_x = x, best_terms = c.terms;
      best_in_memory = c.ran;
      if (c.ran) best_curve = c.run.mean, best_runs = std::move(c.run.runs);
    }
    const double per_eval = simulated ? simulated_seconds / simulated : 0.0;
    spdlog::info("step 2, evaluation {}{}:{} cost {:.6g} MPa (best {:.6g}); {:.1f} s/evaluation, at most {} left",
                 evaluations, c.ran ? "" : " (from the log)", params_text(x), c.terms.total() * 1e-6, best * 1e-6,
                 per_eval, format_duration(per_eval * (max_evaluations - evaluations)));
    return c.terms.total();
  }
};

// The cost's noise at x: its cost and `count` perturbations of relative size 1e-9 (uncertainty.hpp).
CostNoise measure_noise(Objective& obj, const std::vector<double>& x, double cost_at_x, int count) {
  std::vector<double> samples = {cost_at_x};
  const auto points = noise_points(x, std::size_t(count));
  for (std::size_t j = 0; j < points.size(); ++j)
    samples.push_back(obj.extra_cost(points[j], "noise", obj.noise_index + int(j) + 1, obj.noise_index + count));
  obj.noise_index += count;
  return cost_noise(std::move(samples));
}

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

// The local model around the optimum: the design points, the noise points and the logged simplex evaluations
// near it (reused), then an interval and a verdict per parameter.
void assess_uncertainty(Objective& obj, const CalibrationSpec& spec, CalibrationResult& out) {
  const std::vector<double>& x = obj.best_x;
  const std::size_t n = x.size();
  const double h = spec.uncertainty.design_step;
  std::vector<std::vector<double>> u;
  std::vector<double> costs;
  const auto add = [&](const std::vector<double>& point, double cost) {
    std::vector<double> rel(n);
    for (std::size_t k = 0; k < n; ++k) rel[k] = point[k] / x[k] - 1.0;
    u.push_back(std::move(rel));
    costs.push_back(cost);
  };
  const int noise_count = std::max(spec.noise_samples, 3);
  const auto design = local_design_points(x, spec);
  std::vector<std::vector<double>> batch = noise_points(x, std::size_t(noise_count));
  batch.insert(batch.end(), design.begin(), design.end());
  obj.prefetch(batch);
  out.optimum_noise = measure_noise(obj, x, obj.best, noise_count);
  const auto noise = noise_points(x, out.optimum_noise->samples.size() - 1);
  add(x, obj.best);
  for (std::size_t j = 0; j < noise.size(); ++j) add(noise[j], out.optimum_noise->samples[j + 1]);
  for (std::size_t d = 0; d < design.size(); ++d)
    add(design[d], obj.extra_cost(design[d], "uncertainty", int(d) + 1, int(design.size())));
  // Reused: the simplex's own evaluations within twice the design step (same E_b and held parameters).
  const std::vector<double> key = log_key(obj.model);
  for (const Evaluation& e : obj.log->entries()) {
    if (e.stage != "simplex" || e.params[0] != key[0]) continue;
    std::vector<double> point(n);
    bool near = true;
    for (std::size_t k = 0; k < n; ++k) {
      point[k] = e.params[obj.fit[k] + 1];
      near = near && std::abs(point[k] / x[k] - 1.0) <= 2.0 * h;
    }
    if (near && point != x) add(point, e.cost);
  }
  out.interval_threshold = std::max(out.optimum_noise->threshold(), spec.ftol_rel * obj.best);
  spdlog::info("the intervals bound a cost rise of {:.3g} MPa ({}: the noise threshold is {:.3g} MPa, ftol_rel x the "
               "cost {:.3g} MPa)", out.interval_threshold * 1e-6,
               out.interval_threshold > out.optimum_noise->threshold() ? "the simplex's tolerance" : "the noise",
               out.optimum_noise->threshold() * 1e-6, spec.ftol_rel * obj.best * 1e-6);
  out.intervals = parameter_intervals(obj.names, x, u, costs, out.interval_threshold, spec.uncertainty);
  out.design_step = h;
  // A point clearly below the optimum (by more than the search was asked to resolve): the search stopped before
  // the minimum, and the intervals describe a slope, not a minimum. Every parameter such a point moves is not
  // determined: the cost still falls along it.
  const auto lowest = std::min_element(costs.begin(), costs.end());
  if (*lowest < obj.best - out.interval_threshold) {
    std::string where;
    for (std::size_t k = 0; k < n; ++k) where += fmt::format(" {} {:+.3g} %", obj.names[k], 100.0 * u[lowest - costs.begin()][k]);
    spdlog::warn("the fitted point is not a minimum: {:.3g} % lower cost at{} from it; the search stopped before the "
                 "minimum (raise max_evaluations, or restart from the lower point with --start)",
                 100.0 * (1.0 - *lowest / obj.best), where);
    for (std::size_t j = 0; j < costs.size(); ++j) {
      if (!(costs[j] < obj.best - out.interval_threshold)) continue;
      for (std::size_t k = 0; k < n; ++k) {
        ParameterInterval& iv = out.intervals[k];
        if (std::abs(u[j][k]) < 1e-6 || iv.verdict == Determination::not_determined) continue;
        iv.reason = fmt::format("the cost still falls along it ({:.3g} % lower at {} {:+.3g} %): the search stopped "
                                "on a slope; by its interval alone {} ({})",
                                100.0 * (1.0 - costs[j] / obj.best), iv.name, 100.0 * u[j][k], to_string(iv.verdict),
                                iv.reason);
        iv.verdict = Determination::not_determined;
      }
    }
  }
  for (const ParameterInterval& iv : out.intervals)
    spdlog::info("{} = {:.6g}: {} ({})", iv.name, iv.value, to_string(iv.verdict), iv.reason);
}

// NLopt turns an exception thrown by the objective into a bare "nlopt failure": keep ours (a full disk, a
// failed run) and stop the optimiser, so that calibrate() can rethrow it with its message.
double nlopt_objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  Objective& obj = *static_cast<Objective*>(data);
  try {
    return obj(x);
  } catch (...) {
    obj.error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

std::string format_vector(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += fmt::format(" {:.6g}", x);
  return out;
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maximum number of evaluations reached";
    case nlopt::MAXTIME_REACHED: return "maximum time reached";
    default: return "stopped";
  }
}

// Each coordinate's initial step: rel x, signed, like fminsearch.
std::vector<double> simplex_step(const std::vector<double>& x, double rel) {
  std::vector<double> step(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) step[k] = rel * x[k];
  return step;
}

// Step 2: the simplex from x, restarted from its best point while a restart still lowers the cost (by ftol_rel),
// within what is left of the budget. x ends at the best point.
void run_simplex(Objective& obj, const CalibrationSpec& spec, std::vector<double>& x, CalibrationResult& out) {
  const std::size_t n = x.size();
  for (int round = 0; round <= spec.restarts; ++round) {
    const double before = obj.best;
    const int left = obj.max_evaluations - obj.evaluations;
    if (left <= int(n) + 1) break;
    const std::vector<double> step = simplex_step(x, round == 0 ? spec.initial_step : spec.restart_step);
    obj.prefetch(obj.simplex_guesses(x, step));
    nlopt::opt opt(nlopt::LN_NELDERMEAD, unsigned(n));
    if (!spec.lower.empty()) opt.set_lower_bounds(spec.lower);
    if (!spec.upper.empty()) opt.set_upper_bounds(spec.upper);
    opt.set_initial_step(step);
    opt.set_xtol_rel(spec.xtol_rel);
    opt.set_ftol_rel(spec.ftol_rel);
    if (out.start_noise) opt.set_ftol_abs(out.start_noise->threshold());
    opt.set_maxeval(left);
    opt.set_min_objective(nlopt_objective, &obj);
    double best = 0.0;
    try {
      out.stop_reason = result_name(opt.optimize(x, best));
    } catch (const nlopt::roundoff_limited&) {
      out.stop_reason = "round-off limited";
    } catch (const nlopt::forced_stop&) {
      if (obj.error) std::rethrow_exception(obj.error);
      throw;
    } catch (const std::invalid_argument& e) {  // NLopt's own checks: the config's checks should have caught it
      throw std::runtime_error(fmt::format("NLopt refused the simplex ({}): start{}, initial step{}", e.what(),
                                           format_vector(x), format_vector(step)));
    }
    x = obj.best_x;
    if (round > 0) out.stop_reason += fmt::format(" after {} restart(s)", round);
    if (round > 0 && !(obj.best < before * (1.0 - spec.ftol_rel))) break;  // the restart found nothing better
    if (round < spec.restarts) spdlog::info("step 2: simplex stopped ({}); restarting from the best point", out.stop_reason);
  }
}

// The objective as a method of optimizer.hpp sees it.
struct ObjectiveSearch final : SearchObjective {
  Objective& obj;
  explicit ObjectiveSearch(Objective& o) : obj(o) {}
  double cost(const std::vector<double>& x) override { return obj(x); }
  void ahead(const std::vector<std::vector<double>>& xs) override { obj.prefetch(xs); }
  int evaluations() const override { return obj.evaluations; }
};

// Step 2 from x by a method other than Nelder-Mead. x ends at the best point.
void run_search(Objective& obj, const CalibrationSpec& spec, std::vector<double>& x, CalibrationResult& out) {
  SearchSpec s;
  s.method = spec.method;
  s.lower = spec.lower, s.upper = spec.upper;
  s.max_evaluations = obj.max_evaluations;
  s.ftol_rel = spec.ftol_rel, s.xtol = spec.xtol_rel;
  if (out.start_noise) s.ftol_abs = out.start_noise->threshold();
  s.initial_step = spec.initial_step, s.population = spec.population, s.sigma0 = spec.sigma0;
  s.seed = spec.global_seed;
  ObjectiveSearch objective(obj);
  const SearchResult r = search(objective, x, s);
  out.stop_reason = r.generations > 0 ? fmt::format("{} after {} generations", r.stop_reason, r.generations)
                                      : r.stop_reason;
  x = obj.best_x;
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
    ModelSpec fitted = obj.model;
    for (std::size_t k = 0; k < obj.fit.size(); ++k) set_parameter(fitted.bond_law, obj.fit[k], obj.best_x[k]);
    const double e_law = simulated_modulus(p, spec, log, fitted, out.modulus_window, "modulus_check", round, ranks);
    out.law_modulus = e_law;
    const double miss = e_law / target - 1.0;
    spdlog::info("step 1 check {}: the fitted law gives E = {:.6g} MPa at E_b = {:.6g} MPa ({:+.2f} % of the measured)",
                 round, e_law * 1e-6, obj.model.bond_youngs * 1e-6, 100.0 * miss);
    if (std::abs(miss) <= spec.modulus_tolerance) return;
    if (round > spec.max_consistency_rounds) {
      spdlog::warn("step 1: the fitted law's modulus is still {:+.2f} % off the measured after {} more round(s) of "
                   "step 2; E_b is biased by about as much (raise max_consistency_rounds)",
                   100.0 * miss, out.consistency_rounds);
      return;
    }
    const double youngs_before = obj.model.bond_youngs;
    const std::string reason_before = out.stop_reason;
    Objective::Best before = obj.take_best();
    obj.max_evaluations = obj.evaluations + per_start;
    obj.model.bond_youngs *= target / e_law;
    ++out.consistency_rounds;
    spdlog::info("step 1: E_b rescaled to {:.6g} MPa; step 2 again from the fitted point", obj.model.bond_youngs * 1e-6);
    run_step2(obj, spec, x, out);
    if (obj.best < before.cost) continue;
    spdlog::warn("step 1: with E_b rescaled to {:.6g} MPa step 2 fits the curve worse ({:.5g} MPa against {:.5g} MPa "
                 "at E_b = {:.6g} MPa): that round is undone, and the fitted law's modulus misses the measured one "
                 "by {:+.2f} %; the law may lie in a false valley, or bonds yield inside the modulus window "
                 "(docs/calibration.md, \"Step 1\")",
                 obj.model.bond_youngs * 1e-6, obj.best * 1e-6, before.cost * 1e-6, youngs_before * 1e-6,
                 100.0 * miss);
    obj.model.bond_youngs = youngs_before;
    obj.restore_best(std::move(before));
    x = obj.best_x;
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
    const int before = obj.evaluations;
    obj.max_evaluations = before + per_start;
    std::vector<double> x = starts[s];
    run_step2(obj, spec, x, out);
    r.fitted = obj.best_x, r.cost = obj.best, r.stop_reason = out.stop_reason;
    r.evaluations = obj.evaluations - before;
    // Its first evaluation logged it (none when no budget was left for this start).
    r.from_cost = r.evaluations > 0 ? obj.cost_at(starts[s], "simplex", before + 1).terms.total() : std::nan("");
    out.starts.push_back(r);
    if (!best || obj.best < best->cost) {
      best = obj.take_best(), best_reason = out.stop_reason;
    } else {
      obj.forget_best();
    }
  }
  obj.restore_best(std::move(*best));
  out.stop_reason = best_reason;
}

// Whether each start's optimum lies within the intervals of the best (within 5 % of it, parameter by parameter,
// where no interval was assessed). A start that ended as low as the best (its cost within the intervals'
// threshold of it) but outside the best's interval of a parameter makes that parameter not determined, whatever
// its interval says: the curve then fits as well at two places along it. A start that ended clearly higher (by
// more than the threshold) found another valley, not another answer: it is reported, and it leaves the verdicts
// as they are.
void judge_starts(const std::vector<double>& best, CalibrationResult& out) {
  out.starts_agree = true;
  std::vector<std::string> elsewhere(best.size());  // per parameter: the other starts' values outside its interval
  const double best_cost = std::min_element(out.starts.begin(), out.starts.end(), [](const auto& a, const auto& b) {
                             return a.cost < b.cost;
                           })->cost;
  for (StartResult& s : out.starts) {
    s.agrees = true;
    s.costlier = s.cost > best_cost + out.interval_threshold;
    for (std::size_t k = 0; k < best.size(); ++k) {
      const double v = s.fitted[k];
      bool inside;
      if (k < out.intervals.size())
        inside = (!out.intervals[k].lower || v >= *out.intervals[k].lower) &&
                 (!out.intervals[k].upper || v <= *out.intervals[k].upper);
      else
        inside = std::abs(v / best[k] - 1.0) <= 0.05;
      s.agrees = s.agrees && inside;
      if (!inside && !s.costlier) elsewhere[k] += fmt::format("{}{:.4g}", elsewhere[k].empty() ? "" : ", ", v);
    }
    out.starts_agree = out.starts_agree && (s.agrees || s.costlier);
  }
  for (std::size_t k = 0; k < out.intervals.size() && k < best.size(); ++k) {
    if (elsewhere[k].empty()) continue;
    ParameterInterval& iv = out.intervals[k];
    iv.reason = fmt::format("another start ended as low at {} (this one at {:.4g}): the curve fits as well at "
                            "more than one place along it; by its interval alone {} ({})",
                            elsewhere[k], iv.value, to_string(iv.verdict), iv.reason);
    iv.verdict = Determination::not_determined;
    spdlog::info("{} = {:.6g}: {} ({})", iv.name, iv.value, to_string(iv.verdict), iv.reason);
  }
  if (out.starts.size() > 1 && !out.starts_agree)
    spdlog::warn("the {} starts of step 2 do not agree: one ended as low as the best outside its intervals "
                 "(report.md, \"Starts\"): the curve fits as well at more than one place", out.starts.size());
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

CalibrationResult calibrate(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log,
                            const Ranks& ranks) {
  const auto t0 = Clock::now();
  CalibrationResult out;
  out.model = p.model;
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
  if (spec.fit_modulus) fit_modulus(p, spec, log, out.model, ranks, out);
  out.elastic_bond_youngs = out.model.bond_youngs;

  Objective obj;
  obj.problem = &p, obj.spec = &spec, obj.log = &log, obj.ranks = &ranks, obj.model = out.model;
  obj.compression = p.compression;
  obj.compression.unstable_retries = spec.unstable_retries;
  obj.fit = fit_indices(p.model.bond_law, spec);
  obj.names = fitted_names(p.model.bond_law, spec);
  const std::size_t n = obj.fit.size();
  obj.max_evaluations = spec.max_evaluations > 0 ? spec.max_evaluations : int(200 * n);
  if (obj.max_evaluations < int(n) + 2)  // the config reader names the key; this guards other callers
    throw std::invalid_argument(fmt::format("calibrate: max_evaluations {} is below n + 2 = {} for {} parameters",
                                            obj.max_evaluations, n + 2, n));
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = parameter(out.model.bond_law, obj.fit[k]);
  out.names = obj.names;
  out.start = x;
  out.method = spec.method;
  // What is known before any cost: the noise points at the start, the global design and the first simplex from
  // the start, as one batch.
  std::vector<std::vector<double>> batch;
  if (spec.noise_samples > 0) {
    batch = noise_points(x, std::size_t(spec.noise_samples));
    batch.insert(batch.begin(), x);
  }
  for (auto& v : global_design_points(spec, n)) batch.push_back(std::move(v));
  if (spec.method == SearchMethod::nelder_mead)
    for (auto& v : obj.simplex_guesses(x, simplex_step(x, spec.initial_step))) batch.push_back(v);
  obj.prefetch(batch);
  if (spec.noise_samples > 0) {
    out.start_noise = measure_noise(obj, x, obj.extra_cost(x, "noise", 0, spec.noise_samples), spec.noise_samples);
    spdlog::info("step 2: cost noise at the start {:.3g} MPa (sd over {} realisations): the simplex stops once its "
                 "vertices' costs differ by less than {:.3g} MPa",
                 out.start_noise->sd * 1e-6, out.start_noise->samples.size(), out.start_noise->threshold() * 1e-6);
  }
  const int per_start = obj.max_evaluations;
  run_starts(obj, spec, global_starts(obj, spec, x, out), per_start, out);
  x = obj.best_x;
  if (spec.fit_modulus && spec.max_consistency_rounds > 0)
    make_modulus_consistent(p, spec, log, obj, x, per_start, ranks, out);
  if (spec.assess_uncertainty) assess_uncertainty(obj, spec, out);
  judge_starts(obj.best_x, out);
  out.fitted = obj.best_x;
  out.model.bond_youngs = obj.model.bond_youngs;  // step 1's, or its check's when that rescaled it
  for (std::size_t k = 0; k < n; ++k) set_parameter(out.model.bond_law, obj.fit[k], obj.best_x[k]);
  out.start_cost = obj.first_terms;
  out.best_cost = obj.best_terms;
  out.evaluations = obj.evaluations;
  out.replayed = obj.replayed;
  if (obj.best_in_memory) {
    out.fitted_curve = obj.best_curve;
    out.fitted_runs = std::move(obj.best_runs);
  } else {  // the optimum came from the log: run it once more for the curve and the final states
    EnsembleRun r = run_compression_ensemble(p.specimens, out.model, obj.compression, Progress::silent(), ranks);
    out.fitted_curve = r.mean;
    out.fitted_runs = std::move(r.runs);
  }
  out.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace aerobpm
