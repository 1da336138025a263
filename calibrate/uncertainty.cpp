#include "calibrate/uncertainty.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace aerobpm {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();

Eigen::VectorXd terms(const std::vector<double>& u) {
  const std::vector<double> t = quadratic_terms(u);
  return Eigen::Map<const Eigen::VectorXd>(t.data(), Eigen::Index(t.size()));
}

// The Hessian of the fitted quadratic from its coefficients (in the order of terms()).
Eigen::MatrixXd hessian(const Eigen::VectorXd& c, std::size_t n) {
  Eigen::MatrixXd h(n, n);
  std::size_t k = 1 + n;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j, ++k) h(i, j) = h(j, i) = (i == j ? 2.0 : 1.0) * c(k);
  return h;
}

std::string percent(double w) { return std::isfinite(w) ? fmt::format("{:.3g} %", 100.0 * w) : "unbounded"; }

// The inverse Hessian, unresolved (flat or downhill) directions at the floor's curvature, and for each parameter
// the share of it that lies along unresolved directions, with the parameter that shares them most.
struct Curvature {
  Eigen::MatrixXd inverse;
  std::vector<double> flat_share;
  std::vector<std::size_t> flat_partner;
};

Curvature curvature(const Eigen::MatrixXd& h, double floor) {
  const std::size_t n = static_cast<std::size_t>(h.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(h);
  Curvature c{Eigen::MatrixXd::Zero(h.rows(), h.cols()), std::vector<double>(n, 0.0), std::vector<std::size_t>(n, n)};
  std::vector<double> partner_weight(n, 0.0);
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    const Eigen::VectorXd v = eig.eigenvectors().col(i);
    // An unresolved direction counts with the floor's curvature: the cost may stay within the noise along it up
    // to the design's reach, no further claim is made. A parameter that lies mostly along such directions is
    // not bounded at all (flat_share).
    c.inverse += v * v.transpose() / std::max(eig.eigenvalues()(i), floor);
    if (eig.eigenvalues()(i) > floor) continue;
    for (std::size_t k = 0; k < n; ++k) {
      c.flat_share[k] += v(Eigen::Index(k)) * v(Eigen::Index(k));
      // The partner: the parameter that moves most with k along the flat directions k itself moves along.
      const double vk2 = v(Eigen::Index(k)) * v(Eigen::Index(k));
      for (std::size_t j = 0; j < n; ++j) {
        const double w = vk2 * v(Eigen::Index(j)) * v(Eigen::Index(j));
        if (j != k && w > partner_weight[k]) partner_weight[k] = w, c.flat_partner[k] = j;
      }
    }
  }
  return c;
}

// The parameter most correlated with k in the resolved part, and the correlation.
std::pair<std::size_t, double> strongest_correlation(const Eigen::MatrixXd& inv, std::size_t k) {
  std::pair<std::size_t, double> best{k, 0.0};
  for (Eigen::Index j = 0; j < inv.rows(); ++j) {
    const double d = inv(Eigen::Index(k), Eigen::Index(k)) * inv(j, j);
    if (std::size_t(j) == k || !(d > 0.0)) continue;
    const double r = inv(Eigen::Index(k), j) / std::sqrt(d);
    if (std::abs(r) > std::abs(best.second)) best = {std::size_t(j), r};
  }
  return best;
}
}  // namespace

std::vector<double> quadratic_terms(const std::vector<double>& u) {
  const std::size_t n = u.size();
  std::vector<double> t;
  t.reserve(1 + n + n * (n + 1) / 2);
  t.push_back(1.0);
  for (double v : u) t.push_back(v);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) t.push_back(u[i] * u[j]);
  return t;
}

CostNoise cost_noise(std::vector<double> samples) {
  if (samples.size() < 2) throw std::invalid_argument("the cost noise needs at least two samples");
  CostNoise n;
  const double m = std::accumulate(samples.begin(), samples.end(), 0.0) / double(samples.size());
  double ss = 0.0;
  for (double s : samples) ss += (s - m) * (s - m);
  n.cost = m;
  n.sd = std::sqrt(ss / double(samples.size() - 1));
  n.samples = std::move(samples);
  return n;
}

double prediction_bound(double mean, double sd, std::size_t n) {
  if (n < 2) return mean + 2.0 * sd;
  const boost::math::students_t t(double(n - 1));
  return mean + boost::math::quantile(t, 0.975) * std::sqrt(1.0 + 1.0 / double(n)) * sd;
}

std::vector<std::vector<double>> noise_points(const std::vector<double>& x, std::size_t count) {
  std::vector<std::vector<double>> points;
  for (std::size_t j = 0; j < count; ++j) {
    std::vector<double> p = x;
    // Sign pattern: bit k of (j + 1) says up or down along coordinate k, so that no two points coincide.
    for (std::size_t k = 0; k < p.size(); ++k) p[k] *= 1.0 + 1e-9 * ((((j + 1) >> k) & 1u) ? 1.0 : -1.0);
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<std::vector<double>> local_design(std::size_t n, double h) {
  std::vector<std::vector<double>> d = {std::vector<double>(n, 0.0)};
  for (std::size_t k = 0; k < n; ++k)
    for (double s : {-h, h}) {
      d.emplace_back(n, 0.0);
      d.back()[k] = s;
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      d.emplace_back(n, 0.0);
      d.back()[i] = d.back()[j] = h;
    }
  return d;
}

const char* to_string(Determination d) {
  switch (d) {
    case Determination::determined: return "determined";
    case Determination::weakly_determined: return "weakly determined";
    default: return "not determined";
  }
}

std::vector<ParameterInterval> parameter_intervals(const std::vector<std::string>& names,
                                                   const std::vector<double>& x_opt,
                                                   const std::vector<std::vector<double>>& u,
                                                   const std::vector<double>& costs, double noise_threshold,
                                                   const UncertaintySpec& spec) {
  const std::size_t n = names.size();
  const std::size_t p = 1 + n + n * (n + 1) / 2;
  if (u.size() != costs.size() || u.size() < p)
    throw std::invalid_argument(fmt::format("a quadratic in {} parameters needs at least {} points, got {}", n, p,
                                            u.size()));
  Eigen::MatrixXd a(Eigen::Index(u.size()), Eigen::Index(p));
  Eigen::VectorXd b(Eigen::Index(u.size()));
  for (std::size_t r = 0; r < u.size(); ++r) a.row(Eigen::Index(r)) = terms(u[r]).transpose(), b(Eigen::Index(r)) = costs[r];
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(b);
  const Eigen::MatrixXd h = hessian(coef, n);

  // Curvatures too small to raise the cost by the threshold within twice the design step are not resolved.
  const double delta = std::max(noise_threshold, 0.0);
  const double reach = 2.0 * spec.design_step;
  const double floor = std::max(2.0 * delta / (reach * reach), std::numeric_limits<double>::min());
  const Curvature c = curvature(h, floor);

  std::vector<ParameterInterval> out;
  for (std::size_t k = 0; k < n; ++k) {
    ParameterInterval iv;
    iv.name = names[k];
    iv.value = x_opt[k];
    const double hkk = h(Eigen::Index(k), Eigen::Index(k));
    iv.conditional_half_width = hkk > floor ? std::sqrt(2.0 * delta / hkk) : kInfinity;
    // Along unresolved directions the cost stays within the noise at least as far as the design reaches: a
    // parameter that moves beyond the determined width along them is not bounded by the curve.
    const bool flat = std::sqrt(c.flat_share[k]) * reach > spec.determined;
    iv.profile_half_width =
        flat ? kInfinity : std::sqrt(2.0 * delta * c.inverse(Eigen::Index(k), Eigen::Index(k)));
    const double w = iv.profile_half_width;
    for (std::size_t j = 0; j < n; ++j)
      iv.profile_direction.push_back(c.inverse(Eigen::Index(j), Eigen::Index(k)) / c.inverse(Eigen::Index(k), Eigen::Index(k)));
    iv.verdict = w <= spec.determined          ? Determination::determined
                 : w <= spec.weakly_determined ? Determination::weakly_determined
                                               : Determination::not_determined;
    if (iv.verdict != Determination::not_determined) {
      const double a1 = x_opt[k] * (1.0 - w), a2 = x_opt[k] * (1.0 + w);
      iv.lower = std::min(a1, a2), iv.upper = std::max(a1, a2);
    }
    // The reason, in words.
    const auto [other, r] = strongest_correlation(c.inverse, k);
    const std::size_t partner = flat ? c.flat_partner[k] : other;
    const bool trades_off = (flat || std::abs(r) >= spec.correlated) && partner < n;
    if (iv.verdict == Determination::determined) {
      iv.reason = fmt::format("the cost rises above its noise within +-{}", percent(w));
    } else if (iv.conditional_half_width > spec.weakly_determined) {
      iv.reason = fmt::format("the cost changes by less than its noise over +-{}: the curve hardly depends on {}",
                              percent(std::min(iv.conditional_half_width, reach)), names[k]);
    } else if (trades_off) {
      iv.reason = fmt::format(
          "alone it moves the cost (+-{} with the others fixed), but it trades off against {} along a valley{}: "
          "the curve fixes a combination of the two, not each",
          percent(iv.conditional_half_width), names[partner],
          flat ? "" : fmt::format(" (correlation {:.2f})", r));
    } else {
      iv.reason = fmt::format("the cost rises above its noise only at +-{}", percent(w));
    }
    out.push_back(std::move(iv));
  }
  return out;
}

std::string intervals_markdown(const std::vector<ParameterInterval>& intervals, const CostNoise& noise,
                               double threshold, const std::string& threshold_source) {
  threshold = std::max(threshold, noise.threshold());
  std::string md = fmt::format(
      "Cost noise (the spread of the cost under relative perturbations of 1e-9, {} realisations): sd {:.3g} MPa "
      "({:.2g} % of the cost); differences below {:.3g} MPa mean nothing.{}\n\n"
      "| parameter | fitted | interval (cost within {:.3g} MPa) | half-width: profile / others fixed | verdict | why |\n"
      "|---|---|---|---|---|---|\n",
      noise.samples.size(), noise.sd * 1e-6, 100.0 * noise.sd / noise.cost, noise.threshold() * 1e-6,
      threshold > noise.threshold()
          ? fmt::format(" The intervals bound a larger rise, {:.3g} MPa: {}.", threshold * 1e-6, threshold_source)
          : std::string(),
      threshold * 1e-6);
  for (const ParameterInterval& iv : intervals) {
    const std::string interval =
        iv.lower ? fmt::format("[{:.4g}, {:.4g}]", *iv.lower, *iv.upper) : std::string("not bounded by the curve");
    md += fmt::format("| {} | {:.6g} | {} | {} / {} | **{}** | {} |\n", iv.name, iv.value, interval,
                      percent(iv.profile_half_width), percent(iv.conditional_half_width), to_string(iv.verdict),
                      iv.reason);
  }
  return md + "\n";
}

}  // namespace aerobpm
