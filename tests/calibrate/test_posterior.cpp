// The posterior's pieces (calibrate/posterior.hpp) on problems with known answers: the grid's moments and
// quantiles against the analytic Gaussian posterior of a linear model, the model error and the autocorrelation
// recovered from residuals drawn with known ones, the surrogate exact on a quadratic, the region's edges.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <random>

#include "calibrate/posterior.hpp"

using namespace aerobpm;

namespace {
// A linear "curve": stress_i(x) = c_i + a_i x_0 + b_i x_1, measured at 60 points with standard errors e_i.
struct LinearCase {
  LikelihoodData data;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd offset;
  std::vector<double> stress(const std::vector<double>& x) const {
    Eigen::VectorXd s = offset + jacobian * Eigen::Vector2d(x[0], x[1]);
    return {s.data(), s.data() + s.size()};
  }
};

LinearCase linear_case(const std::vector<double>& truth, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> normal;
  LinearCase c;
  const int n = 60;
  c.jacobian.resize(n, 2), c.offset.resize(n);
  for (int i = 0; i < n; ++i) {
    const double e = 0.01 * i;
    c.data.strain.push_back(e), c.data.unloading.push_back(false);
    c.jacobian(i, 0) = 1e6 * e, c.jacobian(i, 1) = 1e6 * e * e, c.offset(i) = 1e3;
    c.data.standard_error.push_back(2e3 + 1e2 * i);
  }
  const std::vector<double> clean = c.stress(truth);
  for (int i = 0; i < n; ++i) c.data.stress.push_back(clean[i] + c.data.standard_error[i] * normal(gen));
  return c;
}

// The surrogate from a 3 x 3 grid of runs over the region (exact: the model is linear).
CurveSurrogate surrogate_of(const LinearCase& c, const PosteriorRegion& r) {
  std::vector<std::vector<double>> u, y;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) u.push_back({a, b}), y.push_back(c.stress(r.to_values({a, b})));
  return CurveSurrogate(u, y);
}
}  // namespace

TEST_CASE("posterior: the grid's mean, sd, 90 % interval and correlation are a linear model's Gaussian posterior",
          "[posterior]") {
  const LinearCase c = linear_case({0.5, -0.2}, 3);
  // Least squares, and the posterior's covariance from the variances and the scale the posterior chose.
  PosteriorRegion wide{{0.0, -1.5}, {1.0, 1.1}, {-10.0, -10.0}, {10.0, 10.0}};
  const CurveSurrogate s = surrogate_of(c, wide);
  CHECK(s.rms_residual() < 1e-6);
  // First pass to learn the variances, then a region of +-7 sd around the least-squares point.
  Posterior first = grid_posterior(s, c.data, wide, wide.to_unit({0.5, -0.2}), {"a", "b"}, 0, 1, 101);
  Eigen::VectorXd w(60), y(60);
  for (int i = 0; i < 60; ++i) w(i) = first.weight[i] / first.variance[i], y(i) = c.data.stress[i] - c.offset(i);
  const Eigen::Matrix2d precision = c.jacobian.transpose() * w.asDiagonal() * c.jacobian;
  const Eigen::Vector2d mean = precision.ldlt().solve(c.jacobian.transpose() * w.asDiagonal() * y);
  const Eigen::Matrix2d cov = precision.inverse();
  const double sd0 = std::sqrt(cov(0, 0)), sd1 = std::sqrt(cov(1, 1));
  PosteriorRegion tight{{mean(0) - 7 * sd0, mean(1) - 7 * sd1}, {mean(0) + 7 * sd0, mean(1) + 7 * sd1}, wide.box_lower,
                        wide.box_upper};
  const CurveSurrogate st = surrogate_of(c, tight);
  // sigma_m and rho fixed as in the first pass: taken at the same optimum.
  const Posterior p = grid_posterior(st, c.data, tight, tight.to_unit({0.5, -0.2}), {"a", "b"}, 20000, 7, 201);
  REQUIRE(p.weight[0] == Approx(first.weight[0]).epsilon(1e-9));
  CHECK(p.parameters[0].mean == Approx(mean(0)).margin(0.01 * sd0));
  CHECK(p.parameters[1].mean == Approx(mean(1)).margin(0.01 * sd1));
  CHECK(p.parameters[0].sd == Approx(sd0).epsilon(0.01));
  CHECK(p.parameters[1].sd == Approx(sd1).epsilon(0.01));
  CHECK(p.parameters[0].median == Approx(mean(0)).margin(0.02 * sd0));
  CHECK(p.parameters[0].lower == Approx(mean(0) - 1.6449 * sd0).margin(0.03 * sd0));
  CHECK(p.parameters[0].upper == Approx(mean(0) + 1.6449 * sd0).margin(0.03 * sd0));
  CHECK(p.parameters[1].upper == Approx(mean(1) + 1.6449 * sd1).margin(0.03 * sd1));
  CHECK(p.correlation[0][1] == Approx(cov(0, 1) / (sd0 * sd1)).margin(0.01));
  CHECK(p.correlation[0][1] < -0.5);  // e and e^2 trade off
  CHECK_FALSE(p.parameters[0].reaches_edge);
  // The samples follow the grid: their mean within 4 standard errors.
  double m0 = 0.0;
  for (const auto& x : p.samples) m0 += x[0] / double(p.samples.size());
  CHECK(std::abs(m0 - mean(0)) < 4.0 * sd0 / std::sqrt(double(p.samples.size())));
  // The truth lies inside its 90 % interval.
  CHECK(p.parameters[0].lower < 0.5);
  CHECK(p.parameters[0].upper > 0.5);

  // A region that cuts the posterior reaches its edge; one cut only by the box does not.
  PosteriorRegion cut = tight;
  cut.upper[0] = mean(0) + 0.5 * sd0;
  const Posterior pc = grid_posterior(surrogate_of(c, cut), c.data, cut, cut.to_unit({0.5, -0.2}), {"a", "b"}, 0, 1, 101);
  CHECK(pc.parameters[0].reaches_edge);
  cut.box_upper[0] = cut.upper[0];
  const Posterior pb = grid_posterior(surrogate_of(c, cut), c.data, cut, cut.to_unit({0.5, -0.2}), {"a", "b"}, 0, 1, 101);
  CHECK_FALSE(pb.parameters[0].reaches_edge);
}

TEST_CASE("posterior: the model error and the residuals' autocorrelation are recovered", "[posterior]") {
  std::mt19937_64 gen(11);
  std::normal_distribution<double> normal;
  const std::size_t n = 20000;
  std::vector<double> e(n), r(n), z(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = 1.0 + 0.5 * std::sin(0.01 * double(i)), r[i] = std::sqrt(e[i] * e[i] + 4.0) * normal(gen);
  CHECK(std::sqrt(model_error_variance(r, e)) == Approx(2.0).epsilon(0.03));
  std::vector<double> small(n);
  for (std::size_t i = 0; i < n; ++i) small[i] = 0.5 * e[i] * normal(gen);
  CHECK(model_error_variance(small, e) == 0.0);  // the standard errors alone explain them

  // AR(1) with rho = 0.8 on two branches; the pair across the branches' joint is not counted.
  std::vector<bool> unloading(n);
  double prev = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    unloading[i] = i >= n / 2;
    prev = (i == n / 2 ? 0.0 : 0.8 * prev) + std::sqrt(1 - 0.64) * normal(gen);
    z[i] = prev;
  }
  CHECK(branch_autocorrelation(z, unloading) == Approx(0.8).margin(0.02));
  for (auto& v : z) v = normal(gen);
  CHECK(branch_autocorrelation(z, unloading) < 0.03);
}

TEST_CASE("posterior: joint curves each get their own model error and correlation, and weigh by their own N_eff",
          "[posterior]") {
  // Two curves, 2,000 points each, one in MPa, the other a thousand times smaller, their residuals drawn with
  // sigma_m 2e5 Pa and rho 0.8 on the first, 50 Pa and white on the second; the model's curves do not depend on
  // u (a surrogate of constant curves), so the residuals at the optimum are the draws.
  std::mt19937_64 gen(5);
  std::normal_distribution<double> normal;
  const std::size_t n = 2000;
  std::vector<LikelihoodData> parts(2);
  std::vector<double> model;
  double prev = 0.0;
  for (std::size_t c = 0; c < 2; ++c) {
    parts[c].curves = c + 1;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = (c == 0 ? 1e6 : 1e3) * std::sin(1e-3 * double(i));
      prev = c == 0 ? 0.8 * prev + std::sqrt(1 - 0.64) * normal(gen) : normal(gen);
      parts[c].strain.push_back(1e-4 * double(i)), parts[c].unloading.push_back(false), parts[c].curve.push_back(c);
      parts[c].stress.push_back(s + (c == 0 ? 2e5 : 50.0) * prev), parts[c].standard_error.push_back(0.0);
      model.push_back(s);
    }
  }
  const LikelihoodData data = joined(parts);
  REQUIRE(data.curves == 2);
  REQUIRE(data.stress.size() == 2 * n);
  const CurveSurrogate flat({{-1.0}, {0.0}, {1.0}}, {model, model, model});
  const PosteriorRegion region{{0.0}, {1.0}, {0.0}, {1.0}};
  const Posterior p = grid_posterior(flat, data, region, {0.0}, {"a"}, 0, 1, 11);
  REQUIRE(p.curves.size() == 2);
  CHECK(p.curves[0].model_error == Approx(2e5).epsilon(0.1));
  CHECK(p.curves[1].model_error == Approx(50.0).epsilon(0.05));
  CHECK(p.curves[0].autocorrelation == Approx(0.8).margin(0.03));
  CHECK(p.curves[1].autocorrelation < 0.06);
  CHECK(p.curves[0].data_points == n);
  CHECK(p.model_error == p.curves[0].model_error);  // the measured curve's, as without joint curves
  // Each point counts by its own curve's N_eff / N.
  CHECK(p.weight[0] == Approx(p.curves[0].effective_points / double(n)));
  CHECK(p.weight[n] == Approx(p.curves[1].effective_points / double(n)));
  CHECK(p.weight[n] > 5 * p.weight[0]);
  // A point is read on its own curve.
  const Curve a{{{0.0, 1.0}, {0.0, 1.0}, {}}, {}}, b{{{0.0, 1.0}, {0.0, 7.0}, {}}, {}};
  LikelihoodData two;
  two.strain = {0.5, 0.5}, two.unloading = {false, false}, two.curve = {0, 1}, two.curves = 2;
  CHECK(stress_at_points(std::vector<Curve>{a, b}, two) == std::vector<double>{0.5, 3.5});
}

TEST_CASE("posterior: the surrogate is exact on a quadratic; the region follows the profile, inside the box",
          "[posterior]") {
  const auto f = [](const std::vector<double>& u) {
    return std::vector<double>{1.0 + 2.0 * u[0] - u[1] + 0.5 * u[0] * u[1] + 3.0 * u[2] * u[2], 7.0 * u[0] * u[0]};
  };
  std::vector<std::vector<double>> u, y;
  std::mt19937_64 gen(5);
  for (int r = 0; r < 14; ++r) {
    std::vector<double> p = {double(gen() % 1000) / 500.0 - 1.0, double(gen() % 1000) / 500.0 - 1.0,
                             double(gen() % 1000) / 500.0 - 1.0};
    u.push_back(p), y.push_back(f(p));
  }
  const CurveSurrogate s(u, y);
  CHECK(s.rms_residual() < 1e-12);
  CHECK(s({0.3, -0.7, 0.2})[0] == Approx(f({0.3, -0.7, 0.2})[0]).epsilon(1e-12));
  CHECK(s({0.3, -0.7, 0.2})[1] == Approx(f({0.3, -0.7, 0.2})[1]).epsilon(1e-12));
  CHECK_THROWS(CurveSurrogate({u.begin(), u.begin() + 9}, {y.begin(), y.begin() + 9}));

  const PosteriorRegion r = posterior_region({0.03, -0.5, 250.0}, {0.01, INFINITY, 0.1}, {0.005, -3.0, 1.0},
                                             {0.2, -0.01, 300.0});
  CHECK(r.lower[0] == Approx(0.03 * 0.95));  // 3 x 1 % below the 5 % floor
  CHECK(r.upper[0] == Approx(0.03 * 1.05));
  CHECK(r.lower[1] == Approx(-0.75));  // not determined: +-50 %, beta negative
  CHECK(r.upper[1] == Approx(-0.25));
  CHECK(r.lower[2] == Approx(175.0));
  CHECK(r.upper[2] == 300.0);  // the box
  CHECK(r.to_values(r.to_unit({0.031, -0.4, 290.0}))[2] == Approx(290.0));
}

// Coverage: the truth inside the 90 % interval about 90 % of the time, over repeated synthetic problems whose
// curve and runs each carry realisation noise correlated along the curve (AR(1), rho 0.8), as a DEM curve's do,
// and the surrogate is fitted to 20 noisy runs. Counting the 60 points as independent would make the intervals
// three times too narrow ((1 + rho) / (1 - rho) = 9 in variance).
TEST_CASE("posterior: 90 % intervals cover the truth about 90 % of the time with correlated noise and noisy runs",
          "[posterior]") {
  const std::vector<double> truth = {0.5, -0.2};
  const LinearCase c = linear_case(truth, 1);
  std::mt19937_64 gen(21);
  std::normal_distribution<double> normal;
  const auto noisy = [&](std::vector<double> s) {
    double e = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) s[i] += 2e3 * (e = 0.8 * e + 0.6 * normal(gen));
    return s;
  };
  LinearCase problem = c;
  for (auto& v : problem.data.standard_error) v = 0.0;  // a synthetic curve: no spread over samples
  const PosteriorRegion region{{0.44, -0.5}, {0.56, 0.1}, {-10.0, -10.0}, {10.0, 10.0}};
  const int trials = 40;
  int covered[2] = {0, 0}, covered_plain[2] = {0, 0};
  for (int t = 0; t < trials; ++t) {
    problem.data.stress = noisy(c.stress(truth));
    std::vector<std::vector<double>> u = {region.to_unit(truth)}, y = {noisy(c.stress(truth))};
    for (int r = 0; r < 20; ++r) {
      const std::vector<double> v = {2.0 * (double(gen() % 10000) / 1e4) - 1.0, 2.0 * (double(gen() % 10000) / 1e4) - 1.0};
      u.push_back(v), y.push_back(noisy(c.stress(region.to_values(v))));
    }
    const CurveSurrogate s(u, y);
    const Posterior boot = grid_posterior(s, problem.data, region, u[0], {"a", "b"}, 0, 1, 61, 24);
    const Posterior plain = grid_posterior(s, problem.data, region, u[0], {"a", "b"}, 0, 1, 61, 0);
    for (int k = 0; k < 2; ++k) {
      covered[k] += boot.parameters[k].lower <= truth[k] && truth[k] <= boot.parameters[k].upper;
      covered_plain[k] += plain.parameters[k].lower <= truth[k] && truth[k] <= plain.parameters[k].upper;
    }
  }
  std::printf("coverage of the 90 %% intervals over %d problems: bootstrap %d, %d; surrogate alone %d, %d\n", trials,
              covered[0], covered[1], covered_plain[0], covered_plain[1]);
  // Binomial(40, 0.9): 32 or more with probability 0.96.
  CHECK(covered[0] >= 32);
  CHECK(covered[1] >= 32);
}
