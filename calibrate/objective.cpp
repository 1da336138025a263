#include "calibrate/objective.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string_view>

#include "experiments/progress.hpp"

namespace aerobpm {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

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
  Best b{best_, best_x_, best_terms_, std::move(best_curve_), std::move(best_runs_), best_in_memory_};
  forget_best();
  return b;
}

void Objective::restore_best(Best b) {
  best_ = b.cost, best_x_ = std::move(b.x), best_terms_ = b.terms, best_curve_ = std::move(b.curve);
  best_runs_ = std::move(b.runs), best_in_memory_ = b.in_memory;
}

void Objective::forget_best() {
  best_ = std::numeric_limits<double>::infinity();
  best_in_memory_ = false;
  best_curve_ = {}, best_runs_.clear();
}

ModelSpec Objective::model_at(const std::vector<double>& x) const {
  ModelSpec m = model_;
  for (std::size_t k = 0; k < fit_.size(); ++k) set_parameter(m.bond_law, fit_[k], x[k]);
  return m;
}

bool Objective::logged(const std::vector<double>& key) const {
  for (std::string_view s : kCurveStages)
    if (log_->contains(std::string(s), key)) return true;
  return false;
}

void Objective::prefetch(const std::vector<std::vector<double>>& xs) {
  std::vector<ModelSpec> models;
  std::vector<std::vector<double>> keys;
  for (const auto& x : xs) {
    ModelSpec m = model_at(x);
    std::vector<double> key = log_key(m);
    if (logged(key) || ahead_.count(key) || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    models.push_back(std::move(m)), keys.push_back(std::move(key));
  }
  if (models.size() < 2 && ranks_->size() == 1) return;  // nothing to gain from a batch
  if (models.empty()) return;
  const auto t0 = Clock::now();
  std::vector<EnsembleRun> runs;
  try {
    runs = run_compression_ensembles(problem_->specimens, models, compression_, *ranks_);
  } catch (const std::exception& e) {
    // A batch is only a guess at what comes next: when one of its runs fails, the points are evaluated one by
    // one on request instead, so that every point before the failing one is logged and the error names it.
    spdlog::warn("a batch of {} evaluation(s) computed ahead failed ({}); evaluating them one by one",
                 models.size(), e.what());
    return;
  }
  const double per_point = seconds_since(t0) / double(models.size());
  for (std::size_t j = 0; j < models.size(); ++j) {
    const CostTerms terms = curve_distance(problem_->measured.curve, runs[j].mean, spec_->cost_grid);
    ahead_[keys[j]] = {terms, std::move(runs[j]), per_point};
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
    c.run = std::move(a->second.run), c.terms = a->second.terms, secs = a->second.seconds;
    ahead_.erase(a);
  } else {
    const auto t0 = Clock::now();
    try {
      c.run = run_compression_ensemble(problem_->specimens, m, compression_, Progress::silent(), *ranks_);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("calibrate: the run of {} evaluation {} at{} (E_b = {:.6g} MPa) "
                                           "failed: {}", stage, index, params_text(x), m.bond_youngs * 1e-6,
                                           e.what()));
    }
    c.terms = curve_distance(problem_->measured.curve, c.run.mean, spec_->cost_grid);
    secs = seconds_since(t0);
  }
  log_->append({stage, index, key, c.terms.total(), c.terms.load, c.terms.unload, secs});
  simulated_seconds_ += secs, ++simulated_, c.ran = true;
  return c;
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
  if (c.terms.total() < best_) {
    best_ = c.terms.total(), best_x_ = x, best_terms_ = c.terms;
    best_in_memory_ = c.ran;
    if (c.ran) best_curve_ = c.run.mean, best_runs_ = std::move(c.run.runs);
  }
  const double per_eval = simulated_ ? simulated_seconds_ / simulated_ : 0.0;
  spdlog::info("step 2, evaluation {}{}:{} cost {:.6g} MPa (best {:.6g}); {:.1f} s/evaluation, at most {} left",
               evaluations_, c.ran ? "" : " (from the log)", params_text(x), c.terms.total() * 1e-6, best_ * 1e-6,
               per_eval, format_duration(per_eval * (max_evaluations_ - evaluations_)));
  return c.terms.total();
}

CostNoise Objective::measure_noise(const std::vector<double>& x, double cost_at_x, int count) {
  std::vector<double> samples = {cost_at_x};
  const auto points = noise_points(x, std::size_t(count));
  for (std::size_t j = 0; j < points.size(); ++j)
    samples.push_back(extra_cost(points[j], "noise", noise_index_ + int(j) + 1, noise_index_ + count));
  noise_index_ += count;
  return cost_noise(std::move(samples));
}

}  // namespace aerobpm
