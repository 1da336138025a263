// The global phase's design: a Latin hypercube (every stratum of every coordinate once), maximin among its
// candidates, the same for a seed on every machine, mapped into the bounds on a log scale where they span decades.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "calibrate/global_design.hpp"

using namespace aerobpm;

TEST_CASE("Latin hypercube: each coordinate takes each of the strata once", "[global]") {
  const auto x = latin_hypercube(12, 3, 1);
  REQUIRE(x.size() == 12);
  for (std::size_t d = 0; d < 3; ++d) {
    std::set<int> strata;
    for (const auto& p : x) {
      REQUIRE(p.size() == 3);
      CHECK(p[d] >= 0.0);
      CHECK(p[d] < 1.0);
      strata.insert(int(std::floor(p[d] * 12.0)));
    }
    CHECK(strata.size() == 12);
  }
}

TEST_CASE("Latin hypercube: fixed by its seed, other seeds give other designs, maximin spreads the points",
          "[global]") {
  CHECK(latin_hypercube(8, 3, 7) == latin_hypercube(8, 3, 7));
  CHECK(latin_hypercube(8, 3, 7) != latin_hypercube(8, 3, 8));
  // The values of seed 1 are fixed by splitmix64's definition: a change of generator or of the stratification
  // shows here (and would change every logged global phase, which the log's fingerprint does not see).
  const auto four = latin_hypercube(4, 1, 1, 1);
  CHECK(four[0][0] == 0.61108980426394299);
  CHECK(four[1][0] == 0.11106617520658951);
  CHECK(four[2][0] == 0.94072359797794025);
  CHECK(four[3][0] == 0.46933717169104328);
  const auto smallest = [](const std::vector<std::vector<double>>& x) {
    double m = 1e300;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) {
        double d2 = 0;
        for (std::size_t d = 0; d < x[i].size(); ++d) d2 += (x[i][d] - x[j][d]) * (x[i][d] - x[j][d]);
        m = std::min(m, d2);
      }
    return std::sqrt(m);
  };
  // The best of 20 candidates is at least as spread as the first candidate alone (the same generator stream).
  CHECK(smallest(latin_hypercube(12, 3, 1, 20)) >= smallest(latin_hypercube(12, 3, 1, 1)));
  CHECK(latin_hypercube(0, 3, 1).empty());
}

TEST_CASE("map_to_box: log scale over decades (either sign), linear otherwise, the ends exact", "[global]") {
  const std::vector<double> lower = {0.005, -3.0, 1.0, -1.0}, upper = {0.2, -0.01, 300.0, 1.0};
  const auto lo = map_to_box({0.0, 0.0, 0.0, 0.0}, lower, upper);
  const auto hi = map_to_box({1.0, 1.0, 1.0, 1.0}, lower, upper);
  const auto mid = map_to_box({0.5, 0.5, 0.5, 0.5}, lower, upper);
  for (std::size_t d = 0; d < 4; ++d) {
    CHECK(lo[d] == Approx(lower[d]).epsilon(1e-12));
    CHECK(hi[d] == Approx(upper[d]).epsilon(1e-12));
  }
  CHECK(mid[0] == Approx(std::sqrt(0.005 * 0.2)).epsilon(1e-12));   // geometric mean
  CHECK(mid[1] == Approx(-std::sqrt(3.0 * 0.01)).epsilon(1e-12));
  CHECK(mid[2] == Approx(std::sqrt(300.0)).epsilon(1e-12));
  CHECK(mid[3] == Approx(0.0).margin(1e-15));                        // bounds of both signs: linear
  CHECK_THROWS(map_to_box({0.5}, lower, upper));
}
