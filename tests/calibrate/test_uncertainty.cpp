// The local model of the cost around an optimum: intervals and verdicts on costs whose curvature is known.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "calibrate/assessment.hpp"
#include "calibrate/uncertainty.hpp"

using namespace aerobpm;

namespace {
using Cost = std::function<double(const std::vector<double>&)>;

std::vector<ParameterInterval> assess(const Cost& f, double threshold, std::size_t n = 3) {
  const std::vector<std::vector<double>> u = local_design(n, 0.1);
  std::vector<double> c;
  for (const auto& p : u) c.push_back(f(p));
  return parameter_intervals({"a", "b", "c"}, {2.0, -0.5, 30.0}, u, c, threshold);
}
}  // namespace

TEST_CASE("the design has one point per coefficient of a quadratic", "[uncertainty]") {
  CHECK(local_design(3, 0.1).size() == 10);
  CHECK(local_design(1, 0.1).size() == 3);
  const auto d = local_design(2, 0.2);
  CHECK(d.back() == std::vector<double>{0.2, 0.2});
}

TEST_CASE("noise points: distinct realisations of the same point to 9 digits; the noise is their spread",
          "[uncertainty]") {
  const std::vector<double> x = {0.0352, -0.3, 30.0};
  const auto p = noise_points(x, 4);
  REQUIRE(p.size() == 4);
  for (std::size_t j = 0; j < p.size(); ++j) {
    for (std::size_t k = 0; k < x.size(); ++k) CHECK(std::abs(p[j][k] / x[k] - 1.0) == Approx(1e-9).epsilon(1e-6));
    for (std::size_t i = 0; i < j; ++i) CHECK(p[i] != p[j]);
  }
  const CostNoise n = cost_noise({1.0, 3.0});
  CHECK(n.cost == 2.0);
  CHECK(n.sd == Approx(std::sqrt(2.0)));
  CHECK(n.threshold() == Approx(2.0 * std::sqrt(2.0)));
  CHECK_THROWS_AS(cost_noise({1.0}), std::invalid_argument);
}


TEST_CASE("the prediction bound of one more realisation: Student's t, wider the fewer the samples", "[uncertainty]") {
  // t_0.975 for 2, 3 and 9 degrees of freedom: 4.3027, 3.1824, 2.2622 (tables of Student's t).
  CHECK(prediction_bound(1.0, 0.5, 3) == Approx(1.0 + 4.30265 * std::sqrt(4.0 / 3.0) * 0.5).epsilon(1e-5));
  CHECK(prediction_bound(1.0, 0.5, 4) == Approx(1.0 + 3.18245 * std::sqrt(5.0 / 4.0) * 0.5).epsilon(1e-5));
  CHECK(prediction_bound(0.0, 1.0, 10) == Approx(2.26216 * std::sqrt(1.1)).epsilon(1e-5));
  CHECK(prediction_bound(2.0, 1.0, 1) == 4.0);  // one sample: no t, the 2-sd rule
}
TEST_CASE("a steep, a shallow and a flat parameter: determined, weakly determined, not determined",
          "[uncertainty]") {
  // cost = 1 + 100 a^2 + 1 b^2 (relative coordinates), c has no effect; threshold 0.02:
  // half-widths sqrt(2 * 0.02 / 200) = 1.41 % and sqrt(2 * 0.02 / 2) = 14.1 %.
  const auto iv = assess([](const auto& u) { return 1.0 + 100.0 * u[0] * u[0] + u[1] * u[1]; }, 0.02);
  REQUIRE(iv.size() == 3);
  CHECK(iv[0].profile_half_width == Approx(std::sqrt(2e-4)).epsilon(1e-9));
  CHECK(iv[0].verdict == Determination::determined);
  REQUIRE(iv[0].lower);
  CHECK(*iv[0].lower == Approx(2.0 * (1.0 - std::sqrt(2e-4))));
  CHECK(iv[1].profile_half_width == Approx(std::sqrt(0.02)).epsilon(1e-9));
  CHECK(iv[1].verdict == Determination::weakly_determined);
  REQUIRE(iv[1].upper);  // beta < 0: the interval's upper end is the less negative one
  CHECK(*iv[1].upper == Approx(-0.5 * (1.0 - std::sqrt(0.02))));
  CHECK(iv[2].verdict == Determination::not_determined);
  CHECK(!iv[2].lower);
  CHECK(iv[2].reason.find("hardly depends on c") != std::string::npos);
}

TEST_CASE("a valley: each parameter moves the cost alone, but only their difference is determined",
          "[uncertainty]") {
  // cost = 1 + 100 (a - b)^2 + 0.01 c^2: along a = b the cost does not change.
  const auto iv = assess([](const auto& u) { return 1.0 + 100.0 * (u[0] - u[1]) * (u[0] - u[1]) + 0.01 * u[2] * u[2]; },
                         0.02);
  for (std::size_t k : {0u, 1u}) {
    INFO(iv[k].reason);
    CHECK(iv[k].verdict == Determination::not_determined);
    CHECK(iv[k].conditional_half_width == Approx(std::sqrt(2e-4)).epsilon(1e-9));
    CHECK(iv[k].reason.find("trades off against " + std::string(k == 0 ? "b" : "a")) != std::string::npos);
  }
}

TEST_CASE("a correlated but bounded pair: weakly determined, the trade-off and its correlation named", "[uncertainty]") {
  // Hessian [[2, 1.95], [1.95, 2]] (x 100): conditional half-width 1.41 %, profile 4.5 times wider (6.4 %).
  const auto f = [](const auto& u) {
    return 1.0 + 100.0 * (u[0] * u[0] + 1.95 * u[0] * u[1] + u[1] * u[1]) + 50.0 * u[2] * u[2];
  };
  const auto iv = assess(f, 0.02);
  const double conditional = std::sqrt(2.0 * 0.02 / 200.0);
  const double profile = std::sqrt(2.0 * 0.02 * 200.0 / (200.0 * 200.0 - 195.0 * 195.0));
  CHECK(iv[0].conditional_half_width == Approx(conditional).epsilon(1e-9));
  CHECK(iv[0].profile_half_width == Approx(profile).epsilon(1e-9));
  CHECK(iv[0].verdict == Determination::weakly_determined);
  INFO(iv[0].reason);
  CHECK(iv[0].reason.find("trades off against b") != std::string::npos);
  CHECK(iv[0].reason.find("(correlation -0.9") != std::string::npos);  // -0.975
  CHECK(iv[2].verdict == Determination::determined);
}

TEST_CASE("noise on the costs: a parameter within the noise is not determined", "[uncertainty]") {
  // The same steep/flat cost with +-0.005 scatter on every point (threshold 0.04).
  int k = 0;
  const auto noisy = [&](const auto& u) { return 1.0 + 100.0 * u[0] * u[0] + ((k++ % 2) ? 0.005 : -0.005); };
  const auto iv = assess(noisy, 0.04);
  CHECK(iv[0].verdict == Determination::determined);
  CHECK(iv[1].verdict == Determination::not_determined);
  CHECK(iv[2].verdict == Determination::not_determined);
}

TEST_CASE("a parameter slightly coupled to a flat one stays determined", "[uncertainty]") {
  // c does not matter, but a's optimum shifts a little with it: (a - 0.05 c)^2. The flat direction is mostly c;
  // a moves along it by at most 0.05 x the design's reach (1 %), within the 5 % of "determined".
  const auto iv = assess([](const auto& u) { return 1.0 + 100.0 * std::pow(u[0] - 0.05 * u[2], 2) + u[1] * u[1]; },
                         0.02);
  CHECK(iv[0].verdict == Determination::determined);
  CHECK(iv[2].verdict == Determination::not_determined);
  CHECK(iv[2].reason.find("hardly depends on c") != std::string::npos);
}

TEST_CASE("a slope is judged at the design's scale: a lower cost 0.02 % away is another realisation", "[uncertainty]") {
  // best 1, threshold 0.1, design step 10 %: clearly lower is below 0.9, on the design's scale is a move >= 5 %.
  const std::vector<std::vector<double>> u = {{0.0002, 0.0, 0.0}, {0.1, 0.0, 0.0}, {0.0, -0.1, 0.0}, {0.0, 0.0, 0.04},
                                              {0.06, -0.06, 0.0}};
  const std::vector<double> costs = {0.5, 0.8, 0.95, 0.7, 0.85};
  CHECK(slope_points(u, costs, 1.0, 0.1, 0.1) == std::vector<std::size_t>{1, 4});
  CHECK(moves_on_design_scale(u[4], 0, 0.1));
  CHECK_FALSE(moves_on_design_scale(u[3], 2, 0.1));
  CHECK(slope_points(u, costs, 1.0, 0.3, 0.1).empty());  // none clearly lower than the threshold allows
}

TEST_CASE("starts: a rival costlier than the best by more than twice the best's excess over the replicate level is a "
          "false valley; one within it keeps the parameters it moved open", "[uncertainty]") {
  CalibrationResult r;
  ParameterInterval a;
  a.name = "a", a.value = 1.0, a.lower = 0.95, a.upper = 1.05, a.verdict = Determination::determined;
  r.intervals = {a};
  r.optimum_noise = cost_noise({1.0, 1.0, 1.0});               // sd 0
  r.replicate = cost_noise({0.9, 1.1, 1.0});                   // mean 1, sd 0.1, 3 samples: level 1 + 0.4969
  r.interval_threshold = 0.1;
  const double level = replicate_level(*r.replicate, *r.optimum_noise);
  REQUIRE(level == Approx(1.0 + 4.30265 * std::sqrt(4.0 / 3.0) * 0.1).epsilon(1e-5));
  const double best = 3.0;  // excess over the level 1.503
  auto judge = [&](double rival_cost) {
    CalibrationResult c = r;
    StartResult s;
    s.fitted = {1.3}, s.cost = rival_cost;  // outside the interval
    c.starts = {s};
    judge_starts({1.0}, best, c);
    return c;
  };
  const CalibrationResult far = judge(best + 2.0 * (best - level) + 0.2);
  CHECK(far.starts[0].dismissed);
  CHECK(far.intervals[0].verdict == Determination::determined);
  const CalibrationResult near = judge(best + 2.0 * (best - level));  // within twice the excess + threshold
  CHECK_FALSE(near.starts[0].dismissed);
  CHECK(near.intervals[0].verdict == Determination::not_determined);
  CHECK_FALSE(near.starts_agree);
}
