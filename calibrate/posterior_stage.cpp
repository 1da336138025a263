#include "calibrate/posterior_stage.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <limits>
#include <memory>

#include "calibrate/global_design.hpp"

namespace aerobpm {

namespace {
constexpr std::uint64_t kDesignSeed = 2, kSampleSeed = 3;
// The surrogate's residual-bootstrap refits the posterior is averaged over (a few seconds of grid work).
constexpr std::size_t kBootstrap = 24;

std::vector<double> bound_or(const std::vector<double>& b, std::size_t n, double fallback) {
  return b.empty() ? std::vector<double>(n, fallback) : b;
}

bool inside(const std::vector<double>& u) {
  for (double v : u)
    if (!(v >= -1.0 && v <= 1.0)) return false;
  return true;
}

// The second pass's region: +-5 sd around the first posterior's mean, within the first region; a side the first
// posterior was cut by stays where it was.
PosteriorRegion narrowed(const Posterior& p) {
  PosteriorRegion r = p.region;
  for (std::size_t j = 0; j < r.lower.size(); ++j) {
    const ParameterPosterior& q = p.parameters[j];
    if (q.reaches_edge) continue;
    r.lower[j] = std::max(r.lower[j], q.mean - 5.0 * q.sd);
    r.upper[j] = std::min(r.upper[j], q.mean + 5.0 * q.sd);
  }
  return r;
}

// Whether some parameter's region shrinks to less than a third: the first surrogate then spread its fit over
// mostly empty space, and its lack of fit there is a bias where the posterior is.
bool worth_a_second_pass(const PosteriorRegion& from, const PosteriorRegion& to) {
  for (std::size_t j = 0; j < from.lower.size(); ++j)
    if (to.upper[j] - to.lower[j] < (from.upper[j] - from.lower[j]) / 3.0) return true;
  return false;
}

// A Latin hypercube of `runs` points over the region (global_design.hpp's, from the unit cube).
std::vector<std::vector<double>> latin_hypercube_over(const PosteriorRegion& region, std::size_t runs,
                                                      std::uint64_t seed) {
  std::vector<std::vector<double>> design;
  for (const auto& c : latin_hypercube(runs, region.lower.size(), seed)) {
    std::vector<double> v(c.size());
    for (std::size_t j = 0; j < c.size(); ++j) v[j] = 2.0 * c[j] - 1.0;
    design.push_back(region.to_values(v));
  }
  return design;
}

// The check: fresh runs at the first samples against the surrogate there, as rms differences over the points,
// against what the fit's residual says a fresh run should differ by (CurveSurrogate::expected_prediction_rms).
void check_surrogate(Objective& obj, const CalibrationSpec& spec, const LikelihoodData& data, PosteriorResult& r) {
  const Posterior& p = r.posterior;
  const std::size_t checks = std::min<std::size_t>(std::size_t(spec.posterior_checks), p.samples.size());
  if (checks == 0) return;
  const std::vector<std::vector<double>> at(p.samples.begin(), p.samples.begin() + std::ptrdiff_t(checks));
  const std::vector<PointCurves> fresh = obj.curves_at(at, "posterior", r.runs + 1);
  for (std::size_t c = 0; c < checks; ++c) {
    const std::vector<double> predicted = (*r.surrogate)(p.region.to_unit(at[c]));
    const std::vector<double> run = stress_at_points(fresh[c], data);
    double sum = 0.0;
    for (std::size_t i = 0; i < run.size(); ++i) sum += (run[i] - predicted[i]) * (run[i] - predicted[i]);
    r.checks.push_back({at[c], std::sqrt(sum / double(run.size()))});
  }
}
}  // namespace

PosteriorResult assess_posterior(Objective& obj, const CalibrationSpec& spec, const CalibrationProblem& problem,
                                 const CalibrationResult& out) {
  const std::vector<double> x = obj.best_x();
  const std::size_t n = x.size();
  std::vector<double> widths(n, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < out.intervals.size() && k < n; ++k) widths[k] = out.intervals[k].profile_half_width;
  const double inf = std::numeric_limits<double>::infinity();
  PosteriorRegion region = posterior_region(x, widths, bound_or(spec.lower, n, -inf), bound_or(spec.upper, n, inf));
  std::vector<LikelihoodData> parts = {likelihood_data(problem.measured)};
  for (std::size_t k = 0; k < problem.joint.size(); ++k) parts.push_back(likelihood_data(problem.joint[k].measured, k + 1));
  const LikelihoodData data = joined(parts);

  // Every run so far (the optimum's curves are the fit's own), for the surrogate of each pass's region.
  PointCurves fitted = {out.fitted_curve};
  fitted.insert(fitted.end(), out.fitted_joint.begin(), out.fitted_joint.end());
  std::vector<std::vector<double>> points = {x}, stresses = {stress_at_points(fitted, data)};
  PosteriorResult r;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<std::vector<double>> design =
        latin_hypercube_over(region, std::size_t(spec.posterior_runs), kDesignSeed + std::uint64_t(pass));
    for (const PointCurves& c : obj.curves_at(design, "posterior", r.runs + 1))
      stresses.push_back(stress_at_points(c, data));
    points.insert(points.end(), design.begin(), design.end());
    r.runs += int(design.size());
    std::vector<std::vector<double>> u, y;
    // The runs inside the region, and the optimum wherever it lies: with it a pass has posterior_runs + 1 >= the
    // quadratic's terms (the config's check).
    for (std::size_t k = 0; k < points.size(); ++k)
      if (const std::vector<double> v = region.to_unit(points[k]); k == 0 || inside(v)) u.push_back(v), y.push_back(stresses[k]);
    r.surrogate = std::make_shared<CurveSurrogate>(u, y);
    r.posterior = grid_posterior(*r.surrogate, data, region, region.to_unit(x), out.names, 2000, kSampleSeed, 0, kBootstrap);
    r.passes = pass + 1;
    const PosteriorRegion next = narrowed(r.posterior);
    if (pass == 1 || !worth_a_second_pass(region, next)) break;
    region = next;
  }
  check_surrogate(obj, spec, data, r);
  for (const ParameterPosterior& q : r.posterior.parameters)
    spdlog::info("posterior: {} mean {:.6g}, median {:.6g}, 90 % in [{:.6g}, {:.6g}]{}", q.name, q.mean, q.median,
                 q.lower, q.upper, q.reaches_edge ? " (cut by the region)" : "");
  return r;
}

}  // namespace aerobpm
