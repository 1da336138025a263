#pragma once
// What a fitted curve does and does not determine (docs/identifiability.md).
//   The cost's noise: a DEM run is chaotic, so a change of a parameter far below any physical effect (relative
//   1e-9) gives another realisation of the same curve, and the cost moves by a random amount. Its spread over a
//   few such perturbations is the noise; a cost difference below it means nothing.
//   The local model: a quadratic fitted by least squares to the cost at a small design around the optimum (the
//   optimum, +-h along each axis, +h on each pair of axes) and at the logged evaluations near it, in relative
//   coordinates u = x / x_opt - 1.
//   The interval of a parameter: where its profile (the model minimised over the other parameters) stays within
//   the noise threshold of the optimum. A parameter that trades off against another along a valley has a narrow
//   conditional interval (the others fixed) but a wide profile one.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace aerobpm {

struct CostNoise {
  double cost = 0.0;            // mean of the samples
  double sd = 0.0;              // their standard deviation
  std::vector<double> samples;  // the cost at the point and at its perturbations
  // Cost differences below this mean nothing: twice the standard deviation.
  double threshold() const { return 2.0 * sd; }
};
CostNoise cost_noise(std::vector<double> samples);

// The 95 % prediction bound of one more sample of a quantity whose mean and sd come from n samples (Student's t,
// t_0.975(n - 1) sqrt(1 + 1/n) sd; 2 sd below two samples): the largest cost another realisation of the same
// curve plausibly has, its spread being itself estimated from a few samples.
double prediction_bound(double mean, double sd, std::size_t n);

// The perturbations of x that measure the noise: x_k (1 + 1e-9 s_jk) with signs s from a fixed pattern, so that
// each of the `count` points is a new realisation yet all are the same point to 9 digits.
std::vector<std::vector<double>> noise_points(const std::vector<double>& x, std::size_t count);

// A full quadratic's terms at u: 1, u_i, u_i u_j (i <= j); (n + 1)(n + 2) / 2 of them.
std::vector<double> quadratic_terms(const std::vector<double>& u);

// The design in relative coordinates: the centre, +-h along each axis, +h on each pair of axes; 1 + 2n + n(n-1)/2
// points, as many as a quadratic in n variables has coefficients.
std::vector<std::vector<double>> local_design(std::size_t n, double h);

enum class Determination { determined, weakly_determined, not_determined };
const char* to_string(Determination d);

struct ParameterInterval {
  std::string name;
  double value = 0.0;
  // Where the profile stays within the noise threshold, as values; nullopt where it does not rise above the
  // noise within the reach of the design (not determined).
  std::optional<double> lower, upper;
  double profile_half_width = 0.0;      // relative (0.05 = +-5 %); infinity when not determined
  double conditional_half_width = 0.0;  // the same with the other parameters fixed
  // The path of the profile: the move of every parameter (relative) per relative move of this one, the others
  // at the quadratic's minimum for it (component k is 1). The valley the interval reads runs along it.
  std::vector<double> profile_direction;
  Determination verdict = Determination::not_determined;
  std::string reason;  // in words
};

struct UncertaintySpec {
  double design_step = 0.1;      // h: +-10 % around the optimum
  double determined = 0.05;      // a profile half-width up to this: determined
  double weakly_determined = 0.2;  // up to this: weakly determined; beyond: not determined
  double correlated = 0.9;       // |correlation| from which a trade-off between two parameters is named
};

// Fits the quadratic to (u, cost) pairs (relative coordinates, at least as many as its coefficients) and assesses
// every parameter against the noise threshold. names and x_opt are the fitted parameters.
std::vector<ParameterInterval> parameter_intervals(const std::vector<std::string>& names,
                                                   const std::vector<double>& x_opt,
                                                   const std::vector<std::vector<double>>& u,
                                                   const std::vector<double>& costs, double noise_threshold,
                                                   const UncertaintySpec& spec = {});

// A Markdown table: parameter, value, interval, verdict, reason; threshold is the cost rise the intervals bound
// (the noise threshold, or a larger rise named by threshold_source).
std::string intervals_markdown(const std::vector<ParameterInterval>& intervals, const CostNoise& noise,
                               double threshold, const std::string& threshold_source = "");

}  // namespace aerobpm
