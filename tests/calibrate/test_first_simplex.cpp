// The calibration evaluates the first simplex of each start and restart ahead of NLopt's requests
// (calibrate/calibration.hpp, first_simplex, simplex_candidates): the points it predicts must be the ones NLopt
// asks for, to the bit, or the evaluations computed ahead are never used (the result would still be right,
// since a request that finds nothing computed runs its own simulation; only the time would be lost).
#include <catch2/catch.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <utility>
#include <vector>

#include "calibrate/calibration.hpp"

using namespace aerobpm;

namespace {
struct Record {
  std::vector<std::vector<double>> points;
  std::size_t wanted = 0;
  std::vector<double> minimum;  // of the objective: at the start, no vertex improves; at 0, every one may
};

double recording_objective(const std::vector<double>& p, std::vector<double>&, void* data) {
  auto& r = *static_cast<Record*>(data);
  if (r.points.size() < r.wanted) r.points.push_back(p);
  double s = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) s += (p[k] - r.minimum[k]) * (p[k] - r.minimum[k]);
  return s;
}

// The first n + 1 points NLopt's Nelder-Mead evaluates from x.
std::vector<std::vector<double>> asked(const std::vector<double>& x, const std::vector<double>& step,
                                       const std::vector<double>& lower, const std::vector<double>& upper,
                                       const std::vector<double>& minimum) {
  Record record{{}, x.size() + 1, minimum};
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

// Each start x with steps as the calibration gives them (signed, relative), inside the bounds, near the upper
// ones and on them.
struct Case {
  std::vector<double> x, step;
};
std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& [x, rel] : std::vector<std::pair<std::vector<double>, double>>{
           {{0.0301, -0.5, 39.7}, 0.05}, {{0.19, -0.5, 280.0}, 0.2}, {{0.2, -0.0101, 300.0}, 0.05}}) {
    std::vector<double> step;
    for (double v : x) step.push_back(rel * v);
    out.push_back({x, step});
  }
  return out;
}

const std::vector<double> lower = {0.005, -3.0, 1.0}, upper = {0.2, -0.01, 300.0};

TEST_CASE("first_simplex: when no vertex improves, the points NLopt's Nelder-Mead asks for, bit for bit",
          "[calibration][ranks]") {
  for (const Case& c : cases()) CHECK(first_simplex(c.x, c.step, lower, upper) == asked(c.x, c.step, lower, upper, c.x));
}

TEST_CASE("simplex_candidates: whichever vertices improve, NLopt asks for some of them, bit for bit",
          "[calibration][ranks]") {
  for (const Case& c : cases()) {
    const auto candidates = simplex_candidates(c.x, c.step, lower, upper);
    CHECK(candidates.size() == 8);
    const auto points = asked(c.x, c.step, lower, upper, {0.0, 0.0, 0.0});
    REQUIRE(points.size() == 4);
    for (const auto& p : points) CHECK(std::find(candidates.begin(), candidates.end(), p) != candidates.end());
  }
}
