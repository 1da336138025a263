#include "calibrate/calibration.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <cmath>
#include <limits>

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A log row's key: E_b and every law parameter, the fitted ones and those held at the model's value, in the
// law's order (the columns of log_columns()).
// The stages whose rows hold the Eq. 3 cost of a curve (the modulus stage holds a modulus).
constexpr const char* kCurveStages[] = {"simplex", "noise", "uncertainty"};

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

// Step 1. The elastic scene: linear elastic bonds, no particle contacts, loading only, to just past the window.
double fit_modulus(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log, ModelSpec& model,
                   CalibrationResult& out) {
  ModelSpec elastic = model;
  elastic.bond_law = LinearElasticLaw{};
  elastic.effects.particle_contacts = elastic.effects.rolling_resistance = elastic.effects.tensile_breakage = false;
  CompressionSpec short_run = p.compression;
  short_run.max_strain = spec.window.to + 2.0 * short_run.strain_spacing;
  short_run.unload = false;
  short_run.punch_speed *= spec.modulus_speed_ratio;
  const double target = out.measured_modulus;
  for (int run = 1; run <= spec.max_modulus_runs; ++run) {
    const std::vector<double> key = log_key(model);
    double e_sim;
    if (auto logged = log.find("modulus", key)) {
      e_sim = logged->cost;
    } else {
      const auto t0 = Clock::now();
      elastic.bond_youngs = model.bond_youngs;
      const EnsembleRun r = run_compression_ensemble(p.specimens, elastic, short_run);
      e_sim = youngs_modulus(r.mean, spec.window);
      log.append({"modulus", run, key, e_sim, 0.0, 0.0, seconds_since(t0)});
    }
    out.modulus_runs = run;
    out.simulated_modulus = e_sim;
    spdlog::info("step 1, run {}: E_b = {:.6g} MPa gives E = {:.6g} MPa (measured {:.6g} MPa, {:+.2f} %)", run,
                 model.bond_youngs * 1e-6, e_sim * 1e-6, target * 1e-6, 100.0 * (e_sim / target - 1.0));
    if (std::abs(e_sim / target - 1.0) <= spec.modulus_tolerance) return e_sim;
    if (run == spec.max_modulus_runs) break;
    model.bond_youngs *= target / e_sim;  // E_sim is proportional to E_b in the elastic regime
  }
  spdlog::warn("step 1: the modulus is still {:+.2f} % off after {} runs", 100.0 * (out.simulated_modulus / target - 1.0),
               spec.max_modulus_runs);
  return out.simulated_modulus;
}

struct Objective {
  const CalibrationProblem* problem = nullptr;
  const CalibrationSpec* spec = nullptr;
  EvaluationLog* log = nullptr;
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

  // The Eq. 3 cost at x (the fitted parameters), from the log when any curve stage holds it (the simplex, the
  // noise and the design points all evaluate the same cost), else simulated and logged under `stage`.
  struct Cost {
    CostTerms terms;
    bool ran = false;
    std::string logged_as;  // the stage of the log row it came from
    EnsembleRun run;
  };
  Cost cost_at(const std::vector<double>& x, const std::string& stage, int index) {
    Cost c;
    ModelSpec m = model;
    for (std::size_t k = 0; k < fit.size(); ++k) set_parameter(m.bond_law, fit[k], x[k]);
    const std::vector<double> key = log_key(m);
    for (const char* s : kCurveStages)
      if (auto logged = log->find(s, key)) {
        c.terms = {logged->cost_load, logged->cost_unload};
        c.logged_as = s;
        return c;
      }
    const auto t0 = Clock::now();
    c.run = run_compression_ensemble(problem->specimens, m, problem->compression);
    c.terms = curve_distance(problem->measured.curve, c.run.mean, spec->cost_grid);
    const double secs = seconds_since(t0);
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
  out.optimum_noise = measure_noise(obj, x, obj.best, std::max(spec.noise_samples, 3));
  const auto noise = noise_points(x, out.optimum_noise->samples.size() - 1);
  add(x, obj.best);
  for (std::size_t j = 0; j < noise.size(); ++j) add(noise[j], out.optimum_noise->samples[j + 1]);
  const auto design = local_design(n, h);
  for (std::size_t d = 1; d < design.size(); ++d) {  // design[0] is the optimum itself
    std::vector<double> point(n);
    for (std::size_t k = 0; k < n; ++k)
      point[k] = std::clamp(x[k] * (1.0 + design[d][k]), std::min(spec.lower[k], spec.upper[k]),
                            std::max(spec.lower[k], spec.upper[k]));
    add(point, obj.extra_cost(point, "uncertainty", int(d), int(design.size()) - 1));
  }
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
  out.intervals = parameter_intervals(obj.names, x, u, costs, out.optimum_noise->threshold(), spec.uncertainty);
  out.design_step = h;
  // A design point clearly below the optimum: the simplex stopped before the minimum, and the intervals describe
  // a slope, not a minimum.
  const auto lowest = std::min_element(costs.begin(), costs.end());
  if (*lowest < obj.best - out.optimum_noise->threshold()) {
    std::string where;
    for (std::size_t k = 0; k < n; ++k) where += fmt::format(" {} {:+.3g} %", obj.names[k], 100.0 * u[lowest - costs.begin()][k]);
    spdlog::warn("the fitted point is not a minimum: {:.3g} % lower cost at{} from it; the simplex stopped before the "
                 "minimum (raise max_evaluations, or restart from the lower point with --start)",
                 100.0 * (1.0 - *lowest / obj.best), where);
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

CalibrationResult calibrate(const CalibrationProblem& p, const CalibrationSpec& spec, EvaluationLog& log) {
  const auto t0 = Clock::now();
  CalibrationResult out;
  out.model = p.model;
  out.measured_modulus = youngs_modulus(p.measured.curve, spec.window);
  out.measured_area = curve_area(p.measured.curve, spec.cost_grid);
  if (spec.fit_modulus) fit_modulus(p, spec, log, out.model, out);

  Objective obj;
  obj.problem = &p, obj.spec = &spec, obj.log = &log, obj.model = out.model;
  obj.fit = fit_indices(p.model.bond_law, spec);
  obj.names = fitted_names(p.model.bond_law, spec);
  const std::size_t n = obj.fit.size();
  obj.max_evaluations = spec.max_evaluations > 0 ? spec.max_evaluations : int(200 * n);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = parameter(out.model.bond_law, obj.fit[k]);
  out.names = obj.names;
  out.start = x;
  if (spec.noise_samples > 0) {
    out.start_noise = measure_noise(obj, x, obj.extra_cost(x, "noise", 0, spec.noise_samples), spec.noise_samples);
    spdlog::info("step 2: cost noise at the start {:.3g} MPa (sd over {} realisations): the simplex stops once its "
                 "vertices' costs differ by less than {:.3g} MPa",
                 out.start_noise->sd * 1e-6, out.start_noise->samples.size(), out.start_noise->threshold() * 1e-6);
  }
  for (int round = 0; round <= spec.restarts; ++round) {
    const double before = obj.best;
    const int left = obj.max_evaluations - obj.evaluations;
    if (left <= int(n) + 1) break;
    std::vector<double> step(n);
    const double rel = round == 0 ? spec.initial_step : spec.restart_step;
    for (std::size_t k = 0; k < n; ++k) step[k] = rel * x[k];  // signed, like fminsearch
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
  if (spec.assess_uncertainty) assess_uncertainty(obj, spec, out);
  out.fitted = obj.best_x;
  for (std::size_t k = 0; k < n; ++k) set_parameter(out.model.bond_law, obj.fit[k], obj.best_x[k]);
  out.start_cost = obj.first_terms;
  out.best_cost = obj.best_terms;
  out.evaluations = obj.evaluations;
  out.replayed = obj.replayed;
  if (obj.best_in_memory) {
    out.fitted_curve = obj.best_curve;
    out.fitted_runs = std::move(obj.best_runs);
  } else {  // the optimum came from the log: run it once more for the curve and the final states
    EnsembleRun r = run_compression_ensemble(p.specimens, out.model, p.compression);
    out.fitted_curve = r.mean;
    out.fitted_runs = std::move(r.runs);
  }
  out.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace aerobpm
