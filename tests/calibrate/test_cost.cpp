// The Eq. 3 cost and the modulus against values computed by hand.
#include <catch2/catch.hpp>

#include "calibrate/cost.hpp"
#include "calibrate/modulus.hpp"

using namespace aerobpm;

namespace {
CurveBranch branch(std::initializer_list<std::pair<double, double>> pts) {
  CurveBranch b;
  for (const auto& [e, s] : pts) b.push(e, s * 1e6);  // stress given in MPa
  return b;
}
}  // namespace

TEST_CASE("Eq. 3 cost: areas between piecewise linear branches", "[cost]") {
  Curve measured, simulated;
  measured.load = branch({{0.0, 0.0}, {0.4, 4.0}});
  simulated.load = branch({{0.0, 0.0}, {0.4, 2.0}});
  // |4 - 2| / 0.4 * e = 5 e MPa on [0, 0.4]: area 5 * 0.4^2 / 2 = 0.4 MPa.
  measured.unload = branch({{0.4, 4.0}, {0.2, 0.0}});
  simulated.unload = branch({{0.4, 4.0}, {0.3, 0.0}});
  // On [0.2, 0.3] only the measured branch: 20 (e - 0.2), area 0.1. On [0.3, 0.4]: |8 - 20 e|, area 0.1.
  const CostTerms t = curve_distance(measured, simulated);
  CHECK(t.load * 1e-6 == Approx(0.4).epsilon(1e-12));
  CHECK(t.unload * 1e-6 == Approx(0.2).epsilon(1e-12));
  CHECK(t.total() * 1e-6 == Approx(0.6).epsilon(1e-12));
  // Symmetric, and zero against itself.
  CHECK(curve_distance(simulated, measured).load == Approx(t.load));
  CHECK(curve_distance(measured, measured).total() == 0.0);
}

TEST_CASE("Eq. 3 cost: crossing branches add both lobes", "[cost]") {
  Curve m, s;
  m.load = branch({{0.0, 0.0}, {0.4, 4.0}});
  s.load = branch({{0.0, 2.0}, {0.4, 2.0}});  // crosses the measured branch at e = 0.2
  m.unload = branch({{0.4, 4.0}, {0.0, 0.0}});
  s.unload = m.unload;
  // Two triangles of base 0.2 and height 2 MPa: 0.4 MPa.
  const CostTerms t = curve_distance(m, s);
  CHECK(t.load * 1e-6 == Approx(0.4).epsilon(1e-9));
  CHECK(t.unload == 0.0);
}

TEST_CASE("Eq. 3 cost: an unloading branch is zero below its residual strain and held beyond its end", "[cost]") {
  const CurveBranch u = branch({{0.4, 3.0}, {0.1, 0.0}});
  CHECK(branch_value(u, 0.05, true) == 0.0);
  CHECK(branch_value(u, 0.25, true) == Approx(1.5e6));
  CHECK(branch_value(u, 0.45, true) == Approx(3.0e6));  // held
  // The integral stops at the largest measured strain: a simulated branch that goes further adds nothing.
  Curve m, s;
  m.load = branch({{0.0, 0.0}, {0.3, 3.0}});
  m.unload = branch({{0.3, 3.0}, {0.2, 0.0}});
  s.load = branch({{0.0, 0.0}, {0.3, 3.0}, {0.5, 100.0}});
  s.unload = m.unload;
  CHECK(curve_distance(m, s).total() == Approx(0.0).margin(1e-9));
  // Area under the measured curve: 0.45 (load triangle) + 0.15 (unload triangle) MPa; with 3001 points on
  // [0, 0.3] the kink at 0.2 is a grid point and the trapezoidal rule is exact.
  CHECK(curve_area(m, 3001) * 1e-6 == Approx(0.6).epsilon(1e-12));
}

TEST_CASE("modulus: least-squares slope of the loading branch between 1 % and 4 %", "[cost]") {
  Curve c;
  for (int k = 0; k <= 100; ++k) {
    const double e = 0.002 * k;
    // Linear with an offset up to 4 %, softer beyond (outside the window).
    c.load.push(e, e <= 0.045 ? 1e5 + 6e6 * e : 1e5 + 6e6 * 0.045 + 1e6 * (e - 0.045));
  }
  CHECK(youngs_modulus(c) == Approx(6e6).epsilon(1e-12));
  CHECK(youngs_modulus(c, {0.05, 0.2}) == Approx(1e6).epsilon(1e-12));
  CHECK_THROWS_WITH(youngs_modulus(c, {0.5, 0.6}), Catch::Contains("only 0 loading points"));
}
