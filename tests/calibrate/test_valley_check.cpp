// The quadratic's valleys checked by runs: the profile at +-5 % with the other parameters minimised.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "calibrate/valley_check.hpp"

using namespace aerobpm;

namespace {
const std::vector<double> kX = {2.0, -0.5, 30.0};
const std::vector<double> kLower = {0.1, -3.0, 1.0}, kUpper = {20.0, -0.01, 300.0};

// Intervals as the quadratic would give them for parameter a in a valley with b: a's profile runs along
// `direction`; b moves the cost alone within 1.4 %, c hardly at all.
std::vector<ParameterInterval> valley_intervals(std::vector<double> direction) {
  std::vector<ParameterInterval> iv(3);
  iv[0].profile_direction = std::move(direction);
  iv[0].conditional_half_width = 0.014;
  iv[1].conditional_half_width = 0.014;
  iv[2].conditional_half_width = INFINITY;
  return iv;
}

double rel(const std::vector<double>& p, std::size_t k) { return p[k] / kX[k] - 1.0; }

ValleyCheck check(const std::vector<ParameterInterval>& iv, const CostFunction& f, std::size_t k = 0) {
  return check_valley({kX, k, iv, kLower, kUpper, 1.0, 0.02, 0.05, 0.1, 12}, f);
}
}  // namespace

TEST_CASE("valley check: a valley that is there is confirmed by its first run on each side", "[uncertainty]") {
  // cost = 1 + 100 (a - b)^2 + 0.01 c^2 (relative coordinates): flat along a = b.
  const auto f = [](const std::vector<double>& p) {
    return 1.0 + 100.0 * std::pow(rel(p, 0) - rel(p, 1), 2) + 0.01 * std::pow(rel(p, 2), 2);
  };
  const ValleyCheck c = check(valley_intervals({1.0, 1.0, 0.0}), f);
  REQUIRE(c.sides.size() == 2);
  CHECK_FALSE(c.rises());
  for (const ValleySide& s : c.sides) {
    CHECK(s.within);
    CHECK(s.runs == 1);
    CHECK(rel(s.point, 0) == Approx(s.move).margin(1e-12));
  }
  CHECK(c.sides[0].move == -0.05);
  CHECK(c.sides[1].move == 0.05);
}

TEST_CASE("valley check: a valley the quadratic placed off its floor is still found by the runs", "[uncertainty]") {
  // The same valley, but the path says b moves 0.6 times a: the first run costs 1 + 100 (0.02)^2 = 1.04, above the
  // threshold 0.02; the minimisation over b and c has to reach the floor (b = a) to confirm it.
  const auto f = [](const std::vector<double>& p) { return 1.0 + 100.0 * std::pow(rel(p, 0) - rel(p, 1), 2); };
  const ValleyCheck c = check(valley_intervals({1.0, 0.6, 0.0}), f);
  REQUIRE(c.sides.size() == 2);
  CHECK_FALSE(c.rises());
  for (const ValleySide& s : c.sides) {
    CHECK(s.within);
    CHECK(s.runs > 1);
    CHECK(s.runs <= 12);
  }
}

TEST_CASE("valley check: a valley that rises within +-5 % is not one; no run goes below the true profile",
          "[uncertainty]") {
  // cost = 1 + 100 (a - b)^2 + 20 a^2: minimised over b, the profile of a is 1 + 20 a^2, 1.05 at +-5 % (above
  // 1.02); the quadratic's path is off (b = 0.6 a), so the runs must descend to it and cannot pass it.
  const auto f = [](const std::vector<double>& p) {
    return 1.0 + 100.0 * std::pow(rel(p, 0) - rel(p, 1), 2) + 20.0 * std::pow(rel(p, 0), 2);
  };
  const ValleyCheck c = check(valley_intervals({1.0, 0.6, 0.0}), f);
  REQUIRE(c.sides.size() == 2);
  CHECK(c.rises());
  for (const ValleySide& s : c.sides) {
    CHECK_FALSE(s.within);
    CHECK(s.runs == 12);
    CHECK(s.cost >= 1.05 - 1e-12);
    CHECK(s.cost < 1.0 + 100.0 * 0.02 * 0.02 + 0.05);  // below the first run: the minimisation moved b
  }
}

TEST_CASE("valley check: a side outside the bounds leaves nothing to check; errors keep their message",
          "[uncertainty]") {
  const auto f = [](const std::vector<double>&) { return 2.0; };
  const std::vector<double> tight_upper = {2.05, -0.01, 300.0};  // a at most +2.5 %
  int runs = 0;
  const auto counted = [&](const std::vector<double>& p) { return ++runs, f(p); };
  CHECK(check_valley({kX, 0, valley_intervals({1.0, 1.0, 0.0}), kLower, tight_upper, 1.0, 0.02, 0.05, 0.1, 12}, counted)
            .sides.empty());
  CHECK(runs == 0);  // not even the side within the box is run
  const auto failing = [](const std::vector<double>&) -> double { throw std::runtime_error("run 3 went unstable"); };
  CHECK_THROWS_WITH(check(valley_intervals({1.0, 1.0, 0.0}), failing), "run 3 went unstable");
}

TEST_CASE("valley check: a negative parameter (beta) moves by its own relative step", "[uncertainty]") {
  // b = -0.5 checked: the runs hold b at -0.5 (1 -+ 0.05), a along the path (direction 0.5 per unit of b).
  std::vector<ParameterInterval> iv(3);
  iv[1].profile_direction = {0.5, 1.0, 0.0};
  iv[0].conditional_half_width = iv[1].conditional_half_width = 0.014;
  iv[2].conditional_half_width = INFINITY;
  const auto f = [](const std::vector<double>& p) { return 1.0 + 100.0 * std::pow(rel(p, 1) - 2.0 * rel(p, 0), 2); };
  const ValleyCheck c = check(iv, f, 1);
  REQUIRE(c.sides.size() == 2);
  CHECK_FALSE(c.rises());
  CHECK(c.sides[0].point[1] == Approx(-0.5 * 0.95));
  CHECK(c.sides[1].point[1] == Approx(-0.5 * 1.05));
  CHECK(c.sides[1].point[0] == Approx(2.0 * 1.025));
}
