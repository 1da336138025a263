#pragma once
// The posterior of the fitted parameters given the measured curve (docs/calibration.md, "The posterior").
//   Likelihood: each measured point (both branches) is the simulated stress there plus a Gaussian error whose
//   variance is the point's standard error squared (the curve's standard deviation over its samples, divided by
//   the square root of their number) plus a model error sigma_m^2, the same at every point of a curve. sigma_m is
//   what the data set: its maximum-likelihood value at the optimum. Neighbouring points' errors are correlated (the
//   model's misfit is smooth along the curve), so the log-likelihood counts N_eff = N (1 - rho) / (1 + rho)
//   independent points, rho the lag-1 autocorrelation of the normalised residuals at the optimum (an AR(1) error).
//   A joint calibration's curves (other densities, bending) each have their own sigma_m, rho and N_eff: their
//   scales differ by orders of magnitude and their misfits are independent of each other.
//   Surrogate: the simulated stress at each measured point as a full quadratic in the region's coordinates,
//   fitted by least squares to a Latin hypercube of runs over the region; checked against fresh runs.
//   Prior: uniform over the region (inside the calibration's box), the posterior truncated at its edges; a
//   parameter whose density at an edge that is not the box's is a tenth of its peak or more has a wider
//   posterior than the region shows.
//   The density is integrated on a grid over the region (three parameters: 41^3 nodes; a node costs a surrogate
//   evaluation, microseconds): deterministic, the same on every rank, and exact to the grid's resolution where a
//   sampler would add its own Monte Carlo error. Samples drawn from the grid feed the corner plot.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "calibrate/measured_curve.hpp"

namespace aerobpm {

// The likelihood's data: the measured points of both branches, in the file's order; in a joint calibration the
// points of every curve, curve after curve, each with its own model error and correlation (set_error_model).
struct LikelihoodData {
  std::vector<double> strain, stress, standard_error;  // SI
  std::vector<bool> unloading;
  std::vector<std::size_t> curve;  // the point's curve: 0 the measured one, k the k-th joint curve
  std::size_t curves = 1;
};
// From a measured curve (curve `index` of a joint calibration): its stress_std column over sqrt(samples) (the
// "# samples = n" line; 1 without it; 0 without the column, the model error then carries the whole scale).
LikelihoodData likelihood_data(const MeasuredCurve& measured, std::size_t index = 0);
// The points of several curves' data, in order (part k's points belong to curve k).
LikelihoodData joined(const std::vector<LikelihoodData>& parts);
// The curves' values at the data's points, each point read on its own curve (cost.hpp's branch_value: the same
// reading of a branch as Eq. 3's).
std::vector<double> stress_at_points(const std::vector<Curve>& curves, const LikelihoodData& d);
inline std::vector<double> stress_at_points(const Curve& c, const LikelihoodData& d) {
  return stress_at_points(std::vector<Curve>{c}, d);
}

// The stress at every data point as a full quadratic in u (the region's coordinates, [-1, 1] per parameter).
class CurveSurrogate {
 public:
  // Least squares over the runs at u[r] with stresses y[r]; at least (d + 1)(d + 2) / 2 runs.
  CurveSurrogate(const std::vector<std::vector<double>>& u, const std::vector<std::vector<double>>& y);
  std::vector<double> operator()(const std::vector<double>& u) const;
  double rms_residual() const { return rms_; }  // of the fit over all runs and points (Pa)
  // What the rms of a fresh run's difference from the surrogate should be where it was fitted: the residual's
  // with the degrees of freedom the fit used, plus the fit's own error, rms sqrt((n + p) / (n - p)) for n runs and
  // p terms (infinite for n = p).
  double expected_prediction_rms() const;
  std::size_t dims() const { return dims_; }
  // The surrogate refitted to its fitted values plus its residuals' rows drawn with replacement (a residual
  // bootstrap: a run's misfit stays whole, its correlation along the curve too). Its spread over such draws is the
  // surrogate's own uncertainty from the runs' realisation noise.
  CurveSurrogate resampled(std::mt19937_64& gen) const;

 private:
  CurveSurrogate() = default;
  void fit(const std::vector<std::vector<double>>& y);
  std::size_t dims_ = 0, points_ = 0;
  std::vector<std::vector<double>> u_, fitted_, residuals_;  // per run
  std::vector<double> coefficients_;  // terms x points, row-major
  double rms_ = 0.0;
};

// The box the posterior lives in: per parameter [lower, upper], and the calibration's bounds it was cut from.
struct PosteriorRegion {
  std::vector<double> lower, upper;
  std::vector<double> box_lower, box_upper;
  std::vector<double> to_values(const std::vector<double>& u) const;
  std::vector<double> to_unit(const std::vector<double>& x) const;
};
// Around the optimum x: +-clamp(factor * its profile half-width, min_width, max_width) of each value (relative),
// inside the box.
PosteriorRegion posterior_region(const std::vector<double>& x, const std::vector<double>& profile_half_widths,
                                 const std::vector<double>& box_lower, const std::vector<double>& box_upper,
                                 double factor = 3.0, double min_width = 0.05, double max_width = 0.5);

struct ParameterPosterior {
  std::string name;
  double mean = 0.0, median = 0.0, lower = 0.0, upper = 0.0;  // lower, upper: the 5 % and 95 % quantiles
  double sd = 0.0;
  bool reaches_edge = false;  // cut by an edge of the region that is not the box's (the density there >= peak / 10)
};

// The error model of one curve's points: its model error, the correlation of its residuals and what that leaves.
struct CurveErrorModel {
  double model_error = 0.0;       // sigma_m (the curve's unit: Pa, or N)
  double autocorrelation = 0.0;   // rho
  double effective_points = 0.0;  // N_eff
  std::size_t data_points = 0;    // N
};

struct Posterior {
  std::vector<ParameterPosterior> parameters;
  std::vector<std::vector<double>> correlation;
  // The measured curve's error model (curves[0]); with joint curves, curves[k] is the k-th one's.
  double model_error = 0.0;        // sigma_m (Pa)
  double autocorrelation = 0.0;    // rho
  double effective_points = 0.0;   // N_eff
  std::size_t data_points = 0;     // N
  std::vector<CurveErrorModel> curves;
  double surrogate_rms = 0.0;      // the surrogate's fit residual (Pa)
  double prediction_rms = 0.0;     // what a fresh run should differ from it by (CurveSurrogate)
  std::size_t bootstrap = 0;       // the surrogate's refits averaged over
  std::size_t grid = 0;            // nodes per parameter
  PosteriorRegion region;
  std::vector<std::vector<double>> samples;  // drawn from the grid, in values
  // -2 log likelihood (up to a constant) at u: the quantity the checks compare between surrogate and runs.
  double chi2(const std::vector<double>& predicted, const LikelihoodData& d) const;
  std::vector<double> variance;  // per data point: standard error^2 + its curve's sigma_m^2
  std::vector<double> weight;    // per data point: its curve's N_eff / N
};

// sigma_m^2 >= 0 maximising the Gaussian likelihood of residuals r with known variances e^2 + sigma_m^2.
double model_error_variance(const std::vector<double>& residuals, const std::vector<double>& standard_errors);
// The lag-1 autocorrelation of z along each branch (pairs of neighbouring points of one branch), in [0, 0.99].
double branch_autocorrelation(const std::vector<double>& z, const std::vector<bool>& unloading);

// The posterior on a grid of `grid` nodes per parameter (0: about 70,000 nodes in all, odd, 11 to 401 a parameter),
// sigma_m and rho taken at u_best (the optimum in the region's coordinates); `samples` draws (seeded). With
// `bootstrap` > 0 the density is the mean of the (normalised) densities of the surrogate and of that many of its
// residual-bootstrap refits: the posterior marginalised over the surrogate's own uncertainty.
Posterior grid_posterior(const CurveSurrogate& surrogate, const LikelihoodData& data, const PosteriorRegion& region,
                         const std::vector<double>& u_best, const std::vector<std::string>& names,
                         std::size_t samples = 2000, std::uint64_t seed = 1, std::size_t grid = 0,
                         std::size_t bootstrap = 0);

// A posterior as a calibration reports it: the density, its surrogate and the check against fresh runs.
struct PosteriorCheck {
  std::vector<double> x;
  double rms = 0.0;  // the run's stresses against the surrogate's there, over the data points (Pa)
};
struct PosteriorResult {
  Posterior posterior;
  std::shared_ptr<const CurveSurrogate> surrogate;
  int runs = 0, passes = 0;  // the design's runs over its passes (the checks not counted)
  std::vector<PosteriorCheck> checks;
};

}  // namespace aerobpm
