#include "calibrate/objective.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string_view>

#include "calibrate/modulus.hpp"
#include "calibrate/space_mapping.hpp"
#include "experiments/progress.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

CompressionSpec window_compression(const CompressionSpec& full, const ModulusWindow& window) {
  CompressionSpec c = full;
  c.max_strain = window.to + 2.0 * c.strain_spacing;
  c.unload = false;
  return c;
}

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

Objective::Objective(const CalibrationProblem& problem, const CalibrationSpec& spec, EvaluationLog& log,
                     const Ranks& ranks, const ModelSpec& model)
    : problem_(&problem),
      compression_(problem.compression),
      spec_(&spec),
      log_(&log),
      ranks_(&ranks),
      model_(model),
      fit_(fit_indices(problem.model.bond_law, spec)),
      names_(fitted_names(problem.model.bond_law, spec)) {
  compression_.unstable_retries = spec.unstable_retries;
}

Objective::Best Objective::take_best() {
  Best b{best_, best_x_, best_terms_, std::move(best_curve_), std::move(best_runs_), std::move(best_joint_),
         best_in_memory_};
  forget_best();
  return b;
}

void Objective::restore_best(Best b) {
  best_ = b.cost, best_x_ = std::move(b.x), best_terms_ = b.terms, best_curve_ = std::move(b.curve);
  best_runs_ = std::move(b.runs), best_joint_ = std::move(b.joint), best_in_memory_ = b.in_memory;
}

void Objective::forget_best() {
  best_ = std::numeric_limits<double>::infinity();
  best_in_memory_ = false;
  best_curve_ = {}, best_runs_.clear(), best_joint_.clear();
}

std::vector<std::vector<Curve>> Objective::joint_curves(const std::vector<ModelSpec>& models) const {
  std::vector<std::vector<Curve>> out(models.size());
  for (const JointCurve& j : problem_->joint) {
    std::vector<Curve> curves = simulate_joint_curve(j, models, problem_->specimens, *ranks_);
    for (std::size_t m = 0; m < models.size(); ++m) out[m].push_back(std::move(curves[m]));
  }
  return out;
}

CostTerms Objective::cost_of(const Curve& curve, const std::vector<Curve>& joint, const ModelSpec& m) const {
  CostTerms t = problem_->correction
                    ? curve_distance(problem_->measured.curve, problem_->correction->apply(curve, fitted_values(m)),
                                     spec_->cost_grid)
                    : curve_distance(problem_->measured.curve, curve, spec_->cost_grid);
  const CostTerms j = joint_distance(problem_->joint, joint, spec_->cost_grid);
  t.load += j.load, t.unload += j.unload;
  return t;
}

ModelSpec Objective::law_at(const std::vector<double>& x) const {
  ModelSpec m = model_;
  for (std::size_t k = 0; k < fit_.size(); ++k) set_parameter(m.bond_law, fit_[k], x[k]);
  return m;
}

ModelSpec Objective::model_at(const std::vector<double>& x) {
  ModelSpec m = law_at(x);
  m.bond_youngs = youngs_at(x);
  return m;
}

void Objective::tie_modulus(double measured_modulus, const ModulusWindow& window) {
  tie_ = Tie{measured_modulus, window, window_compression(compression_, window)};
  // The reference becomes the start law's own E_b, so that the laws near it need one window run each.
  model_.bond_youngs = youngs_at(fitted_values(model_));
}

std::optional<double> Objective::window_modulus(const ModelSpec& m, bool may_run) {
  const std::vector<double> key = log_key(m);
  if (auto logged = log_->find("modulus_law", key)) return logged->cost;
  double modulus, secs;
  if (auto a = windows_ahead_.find(key); a != windows_ahead_.end()) {
    if (!may_run) return a->second.modulus;
    modulus = a->second.modulus, secs = a->second.seconds;
    windows_ahead_.erase(a);
  } else {
    if (!may_run) return std::nullopt;
    const auto t0 = Clock::now();
    try {
      modulus = youngs_modulus(
          run_compression_ensemble(problem_->specimens, m, tie_->compression, Progress::silent(), *ranks_).mean,
          tie_->window);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("calibrate: the window run of {} (E_b = {:.6g} MPa, to tie E_b to the "
                                           "law) failed: {}", params_text(fitted_values(m)), m.bond_youngs * 1e-6,
                                           e.what()));
    }
    secs = seconds_since(t0);
  }
  log_->append({"modulus_law", log_->count("modulus_law") + 1, key, modulus, 0.0, 0.0, secs});
  return modulus;
}

// The modulus is nearly, not exactly, proportional to E_b (at a fixed punch speed the dynamics change with the
// stiffness: 1 % off gave 0.16 % off on the 300-particle specimen), so a correction larger than kTieTolerance is
// refined by the secant through the two runs. Further runs do not pay: between nearby E_b the window modulus of
// a fast or yielding run scatters by 0.1-10 % (measured), and more secant steps chase that scatter. E_b stays
// within a factor kTieRange of the reference: a law that softens inside the window (a modulus near zero or
// negative there) cannot match the measured one with any E_b, and its cost says so.
std::optional<double> Objective::tied_youngs(const std::vector<double>& x, bool may_run, ModelSpec* missing) {
  constexpr double kTieTolerance = 1e-3, kTieRange = 2.0;
  if (!tie_) return model_.bond_youngs;
  ModelSpec m = law_at(x);
  const double target = tie_->measured, lo = m.bond_youngs / kTieRange, hi = m.bond_youngs * kTieRange;
  const auto known = [&](const ModelSpec& at) {
    std::optional<double> s = window_modulus(at, may_run);
    if (!s && missing) *missing = at;
    return s;
  };
  const auto proportional = [&](double e, double s) { return s > 0.0 ? std::clamp(e * target / s, lo, hi) : hi; };
  double e0 = m.bond_youngs;
  std::optional<double> s0 = known(m);
  if (!s0) return std::nullopt;
  double e1 = proportional(e0, *s0);
  for (int run = 2; run <= kTieRuns && std::abs(e1 / e0 - 1.0) > kTieTolerance; ++run) {
    m.bond_youngs = e1;
    const std::optional<double> s1 = known(m);
    if (!s1) return std::nullopt;
    const double slope = (*s1 - *s0) / (e1 - e0);
    const double next = slope > 0.0 ? std::clamp(e1 + (target - *s1) / slope, lo, hi) : proportional(e1, *s1);
    e0 = e1, s0 = s1, e1 = next;
  }
  return e1;
}

double Objective::youngs_at(const std::vector<double>& x) { return *tied_youngs(x, true); }

std::vector<double> Objective::fitted_values(const ModelSpec& m) const {
  std::vector<double> x(fit_.size());
  for (std::size_t k = 0; k < fit_.size(); ++k) x[k] = parameter(m.bond_law, fit_[k]);
  return x;
}

bool Objective::logged(const std::vector<double>& key) const {
  for (std::string_view s : kCurveStages)
    if (log_->contains(std::string(s), key)) return true;
  return false;
}

void Objective::prefetch_windows(const std::vector<std::vector<double>>& xs) {
  // Round by round: the first window run of every law, then the refining ones that those call for.
  for (int round = 1; round <= kTieRuns; ++round) {
    std::vector<ModelSpec> models;
    std::vector<std::vector<double>> keys;
    for (const auto& x : xs) {
      ModelSpec missing;
      if (tied_youngs(x, false, &missing)) continue;
      std::vector<double> key = log_key(missing);
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      models.push_back(std::move(missing)), keys.push_back(std::move(key));
    }
    if (models.empty()) return;
    const auto t0 = Clock::now();
    std::vector<EnsembleRun> runs;
    try {
      runs = run_compression_ensembles(problem_->specimens, models, tie_->compression, *ranks_);
    } catch (const std::exception& e) {
      spdlog::warn("a batch of {} window run(s) computed ahead failed ({}); running them one by one", models.size(),
                   e.what());
      return;
    }
    const double per_point = seconds_since(t0) / double(models.size());
    for (std::size_t j = 0; j < models.size(); ++j)
      windows_ahead_[keys[j]] = {youngs_modulus(runs[j].mean, tie_->window), per_point};
  }
}

void Objective::prefetch(const std::vector<std::vector<double>>& xs) {
  if (tie_ && (xs.size() > 1 || ranks_->size() > 1)) prefetch_windows(xs);
  std::vector<ModelSpec> models;
  std::vector<std::vector<double>> keys;
  for (const auto& x : xs) {
    ModelSpec m = law_at(x);
    const std::optional<double> youngs = tied_youngs(x, false);
    if (!youngs) continue;  // its window run failed in the batch: it runs on request
    m.bond_youngs = *youngs;
    std::vector<double> key = log_key(m);
    if (logged(key) || ahead_.count(key) || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    models.push_back(std::move(m)), keys.push_back(std::move(key));
  }
  if (models.size() < 2 && ranks_->size() == 1) return;  // nothing to gain from a batch
  if (models.empty()) return;
  const auto t0 = Clock::now();
  std::vector<EnsembleRun> runs;
  std::vector<std::vector<Curve>> joint;
  try {
    runs = run_compression_ensembles(problem_->specimens, models, compression_, *ranks_);
    joint = joint_curves(models);
  } catch (const std::exception& e) {
    // A batch is only a guess at what comes next: when one of its runs fails, the points are evaluated one by
    // one on request instead, so that every point before the failing one is logged and the error names it.
    spdlog::warn("a batch of {} evaluation(s) computed ahead failed ({}); evaluating them one by one",
                 models.size(), e.what());
    return;
  }
  const double per_point = seconds_since(t0) / double(models.size());
  for (std::size_t j = 0; j < models.size(); ++j) {
    const CostTerms terms = cost_of(runs[j].mean, joint[j], models[j]);
    ahead_[keys[j]] = {terms, std::move(runs[j]), std::move(joint[j]), per_point};
  }
  spdlog::info("{} evaluation(s) computed ahead, {} run(s) over {} rank(s), {:.1f} s", models.size(),
               models.size() * problem_->specimens.size(), ranks_->size(), per_point * double(models.size()));
}

std::vector<std::vector<double>> Objective::simplex_guesses(const std::vector<double>& x,
                                                            const std::vector<double>& step) const {
  const std::size_t n = x.size(), k = problem_->specimens.size(), r = std::size_t(ranks_->size());
  const auto rounds = [&](std::size_t items) { return (items + r - 1) / r; };
  if (r > 1 && n < 16 && rounds((std::size_t(1) << n) * k) <= (n + 1) * rounds(k))
    return simplex_candidates(x, step, spec_->lower, spec_->upper);
  std::vector<std::vector<double>> certain = first_simplex(x, step, spec_->lower, spec_->upper);
  certain.resize(std::min<std::size_t>(2, certain.size()));
  return certain;
}

Objective::Cost Objective::cost_at(const std::vector<double>& x, const std::string& stage, int index) {
  Cost c;
  const ModelSpec m = model_at(x);
  const std::vector<double> key = log_key(m);
  for (std::string_view s : kCurveStages)
    if (auto logged = log_->find(std::string(s), key)) {
      c.terms = {logged->cost_load, logged->cost_unload};
      c.logged_as = s;
      return c;
    }
  double secs = 0.0;
  if (auto a = ahead_.find(key); a != ahead_.end()) {
    c.run = std::move(a->second.run), c.joint = std::move(a->second.joint), c.terms = a->second.terms;
    secs = a->second.seconds;
    ahead_.erase(a);
  } else {
    const auto t0 = Clock::now();
    try {
      c.run = run_compression_ensemble(problem_->specimens, m, compression_, Progress::silent(), *ranks_);
      c.joint = std::move(joint_curves({m}).front());
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("calibrate: the run of {} evaluation {} at{} (E_b = {:.6g} MPa) "
                                           "failed: {}", stage, index, params_text(x), m.bond_youngs * 1e-6,
                                           e.what()));
    }
    c.terms = cost_of(c.run.mean, c.joint, m);
    secs = seconds_since(t0);
  }
  log_->append({stage, index, key, c.terms.total(), c.terms.load, c.terms.unload, secs});
  simulated_seconds_ += secs, ++simulated_, c.ran = true;
  return c;
}

std::vector<PointCurves> Objective::curves_at(const std::vector<std::vector<double>>& xs, const std::string& stage,
                                             int first_index) {
  if (tie_ && (xs.size() > 1 || ranks_->size() > 1)) prefetch_windows(xs);
  std::vector<ModelSpec> models;
  for (const auto& x : xs) models.push_back(model_at(x));
  const auto t0 = Clock::now();
  std::vector<EnsembleRun> runs;
  std::vector<std::vector<Curve>> joint;
  try {
    runs = run_compression_ensembles(problem_->specimens, models, compression_, *ranks_);
    joint = joint_curves(models);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("calibrate: a run of the {} stage's {} point(s) failed: {}", stage, xs.size(),
                                         e.what()));
  }
  const double per_point = seconds_since(t0) / double(std::max<std::size_t>(xs.size(), 1));
  std::vector<PointCurves> curves;
  for (std::size_t j = 0; j < xs.size(); ++j) {
    const std::vector<double> key = log_key(models[j]);
    if (!logged(key)) {
      const CostTerms t = cost_of(runs[j].mean, joint[j], models[j]);
      log_->append({stage, first_index + int(j), key, t.total(), t.load, t.unload, per_point});
    }
    PointCurves c = {std::move(runs[j].mean)};
    for (Curve& k : joint[j]) c.push_back(std::move(k));
    curves.push_back(std::move(c));
  }
  spdlog::info("{}: {} point(s), {} run(s) over {} rank(s), {:.1f} s", stage, xs.size(),
               xs.size() * problem_->specimens.size(), ranks_->size(), seconds_since(t0));
  return curves;
}

std::string Objective::params_text(const std::vector<double>& x) const {
  std::string params;
  for (std::size_t k = 0; k < x.size(); ++k) params += fmt::format(" {}={:.6g}", names_[k], x[k]);
  return params;
}

double Objective::extra_cost(const std::vector<double>& x, const std::string& stage, int index, int of) {
  const Cost c = cost_at(x, stage, index);
  spdlog::info("{} {}/{}{}:{} cost {:.6g} MPa", stage, index, of, c.ran ? "" : " (from the log)", params_text(x),
               c.terms.total() * 1e-6);
  return c.terms.total();
}

double Objective::operator()(const std::vector<double>& x) {
  ++evaluations_;
  Cost c = cost_at(x, "simplex", evaluations_);
  if (c.logged_as == "simplex") ++replayed_;
  if (evaluations_ == 1) first_terms_ = c.terms;
  const double cost = loading_only_ ? c.terms.load : c.terms.total();
  if (cost < best_) {
    best_ = cost, best_x_ = x, best_terms_ = c.terms;
    best_in_memory_ = c.ran;
    if (c.ran) best_curve_ = c.run.mean, best_runs_ = std::move(c.run.runs), best_joint_ = std::move(c.joint);
  }
  const double per_eval = simulated_ ? simulated_seconds_ / simulated_ : 0.0;
  spdlog::info("step 2, evaluation {}{}:{} {}cost {:.6g} MPa (best {:.6g}); {:.1f} s/evaluation, at most {} left",
               evaluations_, c.ran ? "" : " (from the log)", params_text(x), loading_only_ ? "loading " : "",
               cost * 1e-6, best_ * 1e-6, per_eval, format_duration(per_eval * (max_evaluations_ - evaluations_)));
  return cost;
}

CostNoise Objective::measure_noise(const std::vector<double>& x, double cost_at_x, int count) {
  std::vector<double> samples = {cost_at_x};
  const auto points = noise_points(x, std::size_t(count));
  for (std::size_t j = 0; j < points.size(); ++j)
    samples.push_back(extra_cost(points[j], "noise", noise_index_ + int(j) + 1, noise_index_ + count));
  noise_index_ += count;
  return cost_noise(std::move(samples));
}

CostNoise Objective::replicate_distances(int count) {
  const std::vector<std::vector<double>> points = noise_points(best_x_, std::size_t(count));
  std::vector<ModelSpec> models;
  for (const auto& p : points) models.push_back(model_at(p));
  std::vector<ModelSpec> missing;  // the realisations whose distance the log does not hold (their curves are not kept)
  for (const ModelSpec& m : models)
    if (!log_->contains(std::string(kReplicateStage), log_key(m))) missing.push_back(m);
  std::vector<EnsembleRun> runs;
  std::vector<std::vector<Curve>> joint;
  if (!missing.empty()) {
    if (!best_in_memory_) {  // the best's own curve (from the log so far): kept for the outputs as well
      const ModelSpec best = model_at(best_x_);
      EnsembleRun r = run_compression_ensemble(problem_->specimens, best, compression_, Progress::silent(), *ranks_);
      best_curve_ = r.mean, best_runs_ = std::move(r.runs), best_joint_ = std::move(joint_curves({best}).front());
      best_in_memory_ = true;
    }
    runs = run_compression_ensembles(problem_->specimens, missing, compression_, *ranks_);
    joint = joint_curves(missing);
  }
  std::vector<double> distances;
  std::size_t next = 0;
  for (std::size_t j = 0; j < models.size(); ++j) {
    const std::vector<double> key = log_key(models[j]);
    if (auto logged = log_->find(std::string(kReplicateStage), key)) {
      distances.push_back(logged->cost);
      continue;
    }
    // Between the optimum's curves and its realisation's, each joint curve weighted as in the cost.
    CostTerms t = curve_distance(best_curve_, runs[next].mean, spec_->cost_grid);
    for (std::size_t k = 0; k < problem_->joint.size(); ++k) {
      const CostTerms d = curve_distance(best_joint_[k], joint[next][k], spec_->cost_grid);
      t.load += problem_->joint[k].scale * d.load, t.unload += problem_->joint[k].scale * d.unload;
    }
    ++next;
    log_->append({std::string(kReplicateStage), int(j) + 1, key, t.total(), t.load, t.unload, 0.0});
    distances.push_back(t.total());
  }
  return cost_noise(std::move(distances));
}

}  // namespace aerobpm
