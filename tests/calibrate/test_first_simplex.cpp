// The calibration evaluates the first simplex of each start and restart ahead of NLopt's requests
// (calibrate/calibration.hpp, first_simplex): the points it predicts must be the ones NLopt asks for, in its
// order and to the bit, or the evaluations computed ahead are never used (the result would still be right,
// since a request that finds nothing computed runs its own simulation; only the time would be lost).
#include <catch2/catch.hpp>
#include <nlopt.hpp>

#include <vector>

#include "calibrate/calibration.hpp"

using namespace aerobpm;

namespace {
struct Record {
  std::vector<std::vector<double>> points;
  std::size_t wanted = 0;
};

double recording_objective(const std::vector<double>& p, std::vector<double>&, void* data) {
  auto& r = *static_cast<Record*>(data);
  if (r.points.size() < r.wanted) r.points.push_back(p);
  double s = 0.0;
  for (double v : p) s += v * v;
  return s;
}

// The first n + 1 points NLopt's Nelder-Mead evaluates from x.
std::vector<std::vector<double>> asked(const std::vector<double>& x, const std::vector<double>& step,
                                       const std::vector<double>& lower, const std::vector<double>& upper) {
  Record record{{}, x.size() + 1};
  nlopt::opt opt(nlopt::LN_NELDERMEAD, unsigned(x.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_maxeval(int(x.size()) + 1);
  opt.set_min_objective(recording_objective, &record);
  std::vector<double> start = x;
  double f = 0.0;
  opt.optimize(start, f);
  return record.points;
}
}  // namespace

TEST_CASE("first_simplex: the points NLopt's Nelder-Mead asks for first, bit for bit", "[calibration][ranks]") {
  const std::vector<double> lower = {0.005, -3.0, 1.0}, upper = {0.2, -0.01, 300.0};
  SECTION("inside the bounds, signed steps as the calibration gives them") {
    const std::vector<double> x = {0.0301, -0.5, 39.7}, step = {0.05 * 0.0301, 0.05 * -0.5, 0.05 * 39.7};
    CHECK(first_simplex(x, step, lower, upper) == asked(x, step, lower, upper));
  }
  SECTION("a step beyond the upper bound goes to the bound") {
    const std::vector<double> x = {0.19, -0.5, 280.0}, step = {0.2 * 0.19, 0.2 * -0.5, 0.2 * 280.0};
    CHECK(first_simplex(x, step, lower, upper) == asked(x, step, lower, upper));
  }
  SECTION("at a bound, the other way") {
    const std::vector<double> x = {0.2, -0.0101, 300.0}, step = {0.05 * 0.2, 0.05 * -0.0101, 0.05 * 300.0};
    CHECK(first_simplex(x, step, lower, upper) == asked(x, step, lower, upper));
  }
}
