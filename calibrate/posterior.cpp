#include "calibrate/posterior.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "calibrate/cost.hpp"
#include "calibrate/uncertainty.hpp"

namespace aerobpm {

namespace {
double square(double v) { return v * v; }

// A uniform number in [0, 1) from the engine's bits (std:: distributions differ between libraries).
double uniform(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

// Where the cumulative share q falls in a marginal over G cells of [-1, 1] (linear within a cell).
double marginal_quantile(const std::vector<double>& marginal, double q) {
  const double width = 2.0 / double(marginal.size());
  double below = 0.0;
  for (std::size_t k = 0; k < marginal.size(); ++k) {
    if (below + marginal[k] >= q && marginal[k] > 0.0)
      return -1.0 + width * (double(k) + (q - below) / marginal[k]);
    below += marginal[k];
  }
  return 1.0;
}
}  // namespace

LikelihoodData likelihood_data(const MeasuredCurve& measured, std::size_t index) {
  const double samples = measured.number("samples").value_or(1.0);
  if (!(samples >= 1.0))
    throw std::invalid_argument(measured.path + ": '# samples' must be at least 1 for the posterior's standard errors");
  LikelihoodData d;
  d.curves = index + 1;
  for (const CurveBranch* b : {&measured.curve.load, &measured.curve.unload}) {
    for (std::size_t i = 0; i < b->strain.size(); ++i) {
      d.strain.push_back(b->strain[i]);
      d.stress.push_back(b->stress[i]);
      d.standard_error.push_back(i < b->stress_std.size() ? b->stress_std[i] / std::sqrt(samples) : 0.0);
      d.unloading.push_back(b == &measured.curve.unload);
      d.curve.push_back(index);
    }
  }
  return d;
}

LikelihoodData joined(const std::vector<LikelihoodData>& parts) {
  LikelihoodData d;
  d.curves = 0;
  for (const LikelihoodData& p : parts) {
    d.strain.insert(d.strain.end(), p.strain.begin(), p.strain.end());
    d.stress.insert(d.stress.end(), p.stress.begin(), p.stress.end());
    d.standard_error.insert(d.standard_error.end(), p.standard_error.begin(), p.standard_error.end());
    d.unloading.insert(d.unloading.end(), p.unloading.begin(), p.unloading.end());
    d.curve.insert(d.curve.end(), p.curve.begin(), p.curve.end());
    d.curves = std::max(d.curves, p.curves);
  }
  return d;
}

std::vector<double> stress_at_points(const std::vector<Curve>& curves, const LikelihoodData& d) {
  std::vector<double> s(d.strain.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Curve& c = curves.at(d.curve.empty() ? 0 : d.curve[i]);
    s[i] = branch_value(d.unloading[i] ? c.unload : c.load, d.strain[i], d.unloading[i]);
  }
  return s;
}

CurveSurrogate::CurveSurrogate(const std::vector<std::vector<double>>& u, const std::vector<std::vector<double>>& y)
    : dims_(u.empty() ? 0 : u[0].size()), points_(y.empty() ? 0 : y[0].size()), u_(u) {
  if (u.size() != y.size() || u.size() < quadratic_terms(std::vector<double>(dims_, 0.0)).size())
    throw std::invalid_argument("the posterior's surrogate needs at least as many runs as a quadratic has terms");
  fit(y);
}

void CurveSurrogate::fit(const std::vector<std::vector<double>>& y) {
  const std::size_t terms = quadratic_terms(std::vector<double>(dims_, 0.0)).size();
  Eigen::MatrixXd a(u_.size(), terms), b(y.size(), points_);
  for (std::size_t r = 0; r < u_.size(); ++r) {
    const std::vector<double> t = quadratic_terms(u_[r]);
    for (std::size_t k = 0; k < terms; ++k) a(r, k) = t[k];
    for (std::size_t i = 0; i < points_; ++i) b(r, i) = y[r][i];
  }
  const Eigen::MatrixXd c = a.colPivHouseholderQr().solve(b);
  coefficients_.resize(terms * points_);
  for (std::size_t k = 0; k < terms; ++k)
    for (std::size_t i = 0; i < points_; ++i) coefficients_[k * points_ + i] = c(k, i);
  const Eigen::MatrixXd f = a * c;
  fitted_.assign(u_.size(), std::vector<double>(points_));
  residuals_.assign(u_.size(), std::vector<double>(points_));
  for (std::size_t r = 0; r < u_.size(); ++r)
    for (std::size_t i = 0; i < points_; ++i) fitted_[r][i] = f(r, i), residuals_[r][i] = b(r, i) - f(r, i);
  rms_ = std::sqrt((f - b).squaredNorm() / double(b.size()));
}

double CurveSurrogate::expected_prediction_rms() const {
  const double n = double(u_.size()), p = double(quadratic_terms(std::vector<double>(dims_, 0.0)).size());
  return n > p ? rms_ * std::sqrt((n + p) / (n - p)) : std::numeric_limits<double>::infinity();
}

CurveSurrogate CurveSurrogate::resampled(std::mt19937_64& gen) const {
  CurveSurrogate s;
  s.dims_ = dims_, s.points_ = points_, s.u_ = u_;
  std::vector<std::vector<double>> y = fitted_;
  for (auto& row : y) {
    const std::vector<double>& e = residuals_[std::min(residuals_.size() - 1, std::size_t(uniform(gen) * double(residuals_.size())))];
    for (std::size_t i = 0; i < points_; ++i) row[i] += e[i];
  }
  s.fit(y);
  return s;
}

std::vector<double> CurveSurrogate::operator()(const std::vector<double>& u) const {
  const std::vector<double> t = quadratic_terms(u);
  std::vector<double> s(points_, 0.0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double* c = coefficients_.data() + k * points_;
    for (std::size_t i = 0; i < points_; ++i) s[i] += t[k] * c[i];
  }
  return s;
}

std::vector<double> PosteriorRegion::to_values(const std::vector<double>& u) const {
  std::vector<double> x(u.size());
  for (std::size_t j = 0; j < u.size(); ++j) x[j] = 0.5 * (lower[j] + upper[j]) + 0.5 * (upper[j] - lower[j]) * u[j];
  return x;
}

std::vector<double> PosteriorRegion::to_unit(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) u[j] = (2.0 * x[j] - lower[j] - upper[j]) / (upper[j] - lower[j]);
  return u;
}

PosteriorRegion posterior_region(const std::vector<double>& x, const std::vector<double>& profile_half_widths,
                                 const std::vector<double>& box_lower, const std::vector<double>& box_upper,
                                 double factor, double min_width, double max_width) {
  PosteriorRegion r{{}, {}, box_lower, box_upper};
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double w = std::clamp(factor * profile_half_widths[j], min_width, max_width);  // infinity: max_width
    const double a = x[j] * (1.0 - w), b = x[j] * (1.0 + w);
    r.lower.push_back(std::max(box_lower[j], std::min(a, b)));
    r.upper.push_back(std::min(box_upper[j], std::max(a, b)));
  }
  return r;
}

double model_error_variance(const std::vector<double>& residuals, const std::vector<double>& standard_errors) {
  double largest = 0.0;
  for (double r : residuals) largest = std::max(largest, r * r);
  if (largest == 0.0) return 0.0;
  // d log L / d s = sum r^2 / (e^2 + s)^2 - 1 / (e^2 + s): positive below the maximum, negative above it (s beyond
  // every r^2 makes each term negative). Bisection in log s from a floor far below any residual.
  const auto slope = [&](double s) {
    double g = 0.0;
    for (std::size_t i = 0; i < residuals.size(); ++i) {
      const double v = square(standard_errors[i]) + s;
      g += square(residuals[i]) / (v * v) - 1.0 / v;
    }
    return g;
  };
  double lo = largest * 1e-16, hi = 2.0 * largest;
  if (slope(lo) <= 0.0) return 0.0;  // the standard errors alone explain the residuals
  for (int it = 0; it < 200 && hi / lo > 1.0 + 1e-12; ++it) {
    const double mid = std::sqrt(lo * hi);
    (slope(mid) > 0.0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

double branch_autocorrelation(const std::vector<double>& z, const std::vector<bool>& unloading) {
  double lagged = 0.0, total = 0.0;
  for (std::size_t i = 0; i + 1 < z.size(); ++i)
    if (unloading[i] == unloading[i + 1]) lagged += z[i] * z[i + 1], total += 0.5 * (z[i] * z[i] + z[i + 1] * z[i + 1]);
  return total > 0.0 ? std::clamp(lagged / total, 0.0, 0.99) : 0.0;
}

double Posterior::chi2(const std::vector<double>& predicted, const LikelihoodData& d) const {
  double s = 0.0;
  for (std::size_t i = 0; i < predicted.size(); ++i) s += weight[i] * square(predicted[i] - d.stress[i]) / variance[i];
  return s;
}

namespace {
// Each curve's sigma_m, rho and N_eff, and every point's variance and weight, from the residuals of the surrogate
// at the optimum.
void set_error_model(Posterior& p, const CurveSurrogate& surrogate, const LikelihoodData& data,
                     const std::vector<double>& u_best) {
  const std::size_t n = data.stress.size();
  const std::vector<double> best = surrogate(u_best);
  p.variance.assign(n, 0.0), p.weight.assign(n, 1.0);
  p.curves.assign(data.curves, {});
  for (std::size_t c = 0; c < data.curves; ++c) {
    std::vector<std::size_t> at;
    for (std::size_t i = 0; i < n; ++i)
      if ((data.curve.empty() ? 0 : data.curve[i]) == c) at.push_back(i);
    std::vector<double> residual, standard_error;
    double largest_stress = 0.0;
    for (std::size_t i : at) {
      residual.push_back(best[i] - data.stress[i]), standard_error.push_back(data.standard_error[i]);
      largest_stress = std::max(largest_stress, std::abs(data.stress[i]));
    }
    // A floor far below any measurable stress keeps every variance positive (a synthetic curve without spread
    // reproduced exactly).
    const double sigma2 = std::max(model_error_variance(residual, standard_error), square(1e-9 * largest_stress));
    std::vector<double> z;
    std::vector<bool> unloading;
    for (std::size_t k = 0; k < at.size(); ++k) {
      p.variance[at[k]] = square(standard_error[k]) + sigma2;
      z.push_back(residual[k] / std::sqrt(p.variance[at[k]])), unloading.push_back(data.unloading[at[k]]);
    }
    CurveErrorModel& e = p.curves[c];
    e.model_error = std::sqrt(sigma2), e.data_points = at.size();
    e.autocorrelation = branch_autocorrelation(z, unloading);
    e.effective_points = double(at.size()) * (1.0 - e.autocorrelation) / (1.0 + e.autocorrelation);
    for (std::size_t i : at) p.weight[i] = e.effective_points / double(at.size());
  }
  const CurveErrorModel& m = p.curves.front();
  p.model_error = m.model_error, p.autocorrelation = m.autocorrelation, p.effective_points = m.effective_points;
  p.data_points = m.data_points;
}

// The grid: cell centres of g cells per parameter over [-1, 1]; node k's index along parameter j is digit j of k
// in base g.
struct Grid {
  std::size_t dims, cells, nodes;
  std::vector<double> unit(std::size_t node) const {
    std::vector<double> u(dims);
    for (std::size_t j = 0; j < dims; ++j, node /= cells) u[j] = -1.0 + (2.0 * double(node % cells) + 1.0) / double(cells);
    return u;
  }
};

Grid make_grid(std::size_t dims, std::size_t cells) {
  if (cells == 0) cells = std::clamp<std::size_t>(std::size_t(std::pow(70000.0, 1.0 / double(dims))), 11, 401);
  if (cells % 2 == 0) ++cells;
  std::size_t nodes = 1;
  for (std::size_t j = 0; j < dims; ++j) nodes *= cells;
  return {dims, cells, nodes};
}

// The posterior's weight at every node (summing to 1): the mean of the normalised densities of the surrogate and
// of `bootstrap` refits of it.
std::vector<double> node_weights(const Posterior& p, const CurveSurrogate& surrogate, const LikelihoodData& data,
                                 const Grid& grid, std::size_t bootstrap, std::uint64_t seed) {
  std::vector<double> weight(grid.nodes, 0.0), log_density(grid.nodes);
  std::mt19937_64 refits(seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t b = 0; b <= bootstrap; ++b) {
    const CurveSurrogate s = b == 0 ? surrogate : surrogate.resampled(refits);
    for (std::size_t node = 0; node < grid.nodes; ++node) log_density[node] = -0.5 * p.chi2(s(grid.unit(node)), data);
    const double top = *std::max_element(log_density.begin(), log_density.end());
    double sum = 0.0;
    for (std::size_t node = 0; node < grid.nodes; ++node) sum += std::exp(log_density[node] - top);
    for (std::size_t node = 0; node < grid.nodes; ++node) weight[node] += std::exp(log_density[node] - top) / sum;
  }
  double total = 0.0;
  for (double w : weight) total += w;
  for (double& w : weight) w /= total;
  return weight;
}

// Each parameter's marginal, moments, quantiles and edge, and the correlations.
void summarise(Posterior& p, const std::vector<double>& weight, const Grid& grid,
               const std::vector<std::string>& names) {
  const std::size_t d = grid.dims;
  const PosteriorRegion& region = p.region;
  std::vector<std::vector<double>> marginal(d, std::vector<double>(grid.cells, 0.0));
  std::vector<double> mean(d, 0.0);
  std::vector<std::vector<double>> moment(d, std::vector<double>(d, 0.0));
  for (std::size_t node = 0; node < grid.nodes; ++node) {
    const double w = weight[node];
    const std::vector<double> x = region.to_values(grid.unit(node));
    for (std::size_t j = 0, rest = node; j < d; ++j, rest /= grid.cells) marginal[j][rest % grid.cells] += w;
    for (std::size_t j = 0; j < d; ++j) {
      mean[j] += w * x[j];
      for (std::size_t k = 0; k < d; ++k) moment[j][k] += w * x[j] * x[k];
    }
  }
  p.correlation.assign(d, std::vector<double>(d, 0.0));
  for (std::size_t j = 0; j < d; ++j)
    for (std::size_t k = 0; k < d; ++k) {
      const double cjk = moment[j][k] - mean[j] * mean[k];
      const double vj = moment[j][j] - mean[j] * mean[j], vk = moment[k][k] - mean[k] * mean[k];
      p.correlation[j][k] = vj > 0.0 && vk > 0.0 ? cjk / std::sqrt(vj * vk) : (j == k ? 1.0 : 0.0);
    }
  for (std::size_t j = 0; j < d; ++j) {
    ParameterPosterior q;
    q.name = j < names.size() ? names[j] : "";
    q.mean = mean[j];
    q.sd = std::sqrt(std::max(0.0, moment[j][j] - mean[j] * mean[j]));
    const auto value = [&](double u) {
      return 0.5 * (region.lower[j] + region.upper[j]) + 0.5 * (region.upper[j] - region.lower[j]) * u;
    };
    q.median = value(marginal_quantile(marginal[j], 0.5));
    q.lower = value(marginal_quantile(marginal[j], 0.05)), q.upper = value(marginal_quantile(marginal[j], 0.95));
    // Cut by the region: its density at an edge that is not the box's is a tenth of its peak or more (a Gaussian
    // cut within 2.1 sd of its mode; the 90 % interval would reach beyond it).
    const double tiny = 1e-12 * (std::abs(region.lower[j]) + std::abs(region.upper[j]));
    const double peak = *std::max_element(marginal[j].begin(), marginal[j].end());
    q.reaches_edge = (marginal[j].front() >= 0.1 * peak && region.lower[j] > region.box_lower[j] + tiny) ||
                     (marginal[j].back() >= 0.1 * peak && region.upper[j] < region.box_upper[j] - tiny);
    p.parameters.push_back(q);
  }
}

// Samples: a node by its weight, then a uniform position inside its cell.
std::vector<std::vector<double>> draw_samples(const std::vector<double>& weight, const Grid& grid,
                                              const PosteriorRegion& region, std::size_t samples, std::uint64_t seed) {
  std::vector<double> cumulative(grid.nodes);
  double run = 0.0;
  for (std::size_t node = 0; node < grid.nodes; ++node) cumulative[node] = run += weight[node];
  std::mt19937_64 gen(seed);
  std::vector<std::vector<double>> out;
  for (std::size_t s = 0; s < samples; ++s) {
    const double r = uniform(gen) * run;
    const std::size_t node = std::min<std::size_t>(
        grid.nodes - 1, std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin()));
    std::vector<double> u = grid.unit(node);
    for (double& v : u) v += (uniform(gen) - 0.5) * 2.0 / double(grid.cells);
    out.push_back(region.to_values(u));
  }
  return out;
}
}  // namespace

Posterior grid_posterior(const CurveSurrogate& surrogate, const LikelihoodData& data, const PosteriorRegion& region,
                         const std::vector<double>& u_best, const std::vector<std::string>& names,
                         std::size_t samples, std::uint64_t seed, std::size_t grid_cells, std::size_t bootstrap) {
  Posterior p;
  p.region = region, p.bootstrap = bootstrap;
  p.surrogate_rms = surrogate.rms_residual(), p.prediction_rms = surrogate.expected_prediction_rms();
  set_error_model(p, surrogate, data, u_best);
  const Grid grid = make_grid(surrogate.dims(), grid_cells);
  p.grid = grid.cells;
  const std::vector<double> weight = node_weights(p, surrogate, data, grid, bootstrap, seed);
  summarise(p, weight, grid, names);
  p.samples = draw_samples(weight, grid, region, samples, seed);
  return p;
}

}  // namespace aerobpm
