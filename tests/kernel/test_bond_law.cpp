// The aerogel bond law (docs/model.md section 3) along a prescribed path, through the whole simulation pipeline.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
// The closed form, written independently of the kernel: the state is a function of the path's maximum.
struct ClosedFormAerogel {
  double eps_y, beta, alpha, e;
  double compressive_stress(double c, double c_max) const {
    const double c_collapse = eps_y * (1.0 - 1.0 / beta);
    if (c_max >= c_collapse) return -alpha * e * (c_max - c);  // collapsed: interlocking tension only
    if (c <= eps_y) return e * c;
    return e * eps_y + beta * e * (c - eps_y);  // path-independent softening
  }
};

// Compressive strains the bond is driven through, with the number of steps to reach each from the previous.
struct Waypoint {
  double c;
  int steps;
};

// Drives particle 1 of a bonded pair along x through the waypoints; checks the normal force at every step.
void check_path(const Scene& scene, const ClosedFormAerogel& law, const std::vector<Waypoint>& path,
                double* worst_error, int* collapsed_at_step) {
  Simulation sim(scene);
  const double l0 = scene.bonds.length0[0];
  const double area = std::numbers::pi * scene.bonds.radius[0] * scene.bonds.radius[0];
  const double force_scale = law.e * area * law.eps_y;
  double c_prev = 0.0, c_max = 0.0;
  int step = 0;
  *worst_error = 0.0;
  *collapsed_at_step = -1;
  for (const auto& wp : path) {
    for (int k = 1; k <= wp.steps; ++k, ++step) {
      const double c_target = c_prev + (wp.c - c_prev) * k / wp.steps;
      const double x_target = l0 * (1.0 - c_target);
      auto& p = sim.particles();
      p.velocity[1] = Vec3((x_target - p.position[1].x()) / sim.time_step(), 0.0, 0.0);
      sim.step();
      const double len = (p.position[1] - p.position[0]).norm();
      const double c = (l0 - len) / l0;
      c_max = std::max(c_max, c);
      const double expected = law.compressive_stress(c, c_max) * area;  // force on particle 1 along +x
      const double got = p.force[1].x();
      const double err = expected != 0.0 ? std::abs(got - expected) / std::abs(expected) : std::abs(got) / force_scale;
      *worst_error = std::max(*worst_error, err);
      if (*collapsed_at_step < 0 && sim.bonds().status[0] == BondStatus::collapsed) *collapsed_at_step = step;
      REQUIRE(std::abs(p.force[1].y()) + std::abs(p.force[1].z()) <= 1e-12 * force_scale);
      REQUIRE(p.moment[1].norm() <= 1e-12 * force_scale * l0);
    }
    c_prev = wp.c;
  }
}
}  // namespace

TEST_CASE("law functions: elastic, softening, collapse, interlocking", "[bond_law]") {
  const AerogelLaw k{0.0352, -0.3, 30.0};
  const double e = 50e6;
  BondStatus s = BondStatus::intact;
  double c_max = 0.0;
  CHECK(AerogelLaw::stress(k, -0.01, e, s, c_max) == Approx(-0.01 * e).epsilon(1e-14));  // tension is elastic
  CHECK(AerogelLaw::stress(k, 0.03, e, s, c_max) == Approx(0.03 * e).epsilon(1e-14));
  CHECK(AerogelLaw::stress(k, 0.10, e, s, c_max) == Approx(e * (0.0352 - 0.3 * (0.10 - 0.0352))).epsilon(1e-14));
  CHECK(AerogelLaw::stress(k, 0.05, e, s, c_max) == Approx(e * (0.0352 - 0.3 * (0.05 - 0.0352))).epsilon(1e-14));
  CHECK(s == BondStatus::intact);
  // Collapse at c = eps_y (1 - 1/beta) = 0.152533...
  CHECK(AerogelLaw::stress(k, 0.1525, e, s, c_max) > 0.0);
  CHECK(s == BondStatus::intact);
  CHECK(AerogelLaw::stress(k, 0.1526, e, s, c_max) == 0.0);
  CHECK(s == BondStatus::collapsed);
  CHECK(AerogelLaw::stress(k, 0.20, e, s, c_max) == 0.0);  // no compressive force beyond c_max
  CHECK(c_max == 0.20);
  CHECK(AerogelLaw::stress(k, 0.19, e, s, c_max) == Approx(-30.0 * e * 0.01).epsilon(1e-12));
  CHECK(AerogelLaw::stiffness_ratio(k, BondStatus::collapsed) == 30.0);
}

TEST_CASE("stress-based yield: the yield strain is sigma_y / E per bond", "[bond_law]") {
  const AerogelStressYieldLaw k{2e6, -0.3, 30.0};
  BondStatus s = BondStatus::intact;
  double c_max = 0.0;
  // E = 50 MPa: eps_y = 0.04; E = 100 MPa: eps_y = 0.02.
  CHECK(AerogelStressYieldLaw::stress(k, 0.039, 50e6, s, c_max) == Approx(0.039 * 50e6));
  s = BondStatus::intact, c_max = 0.0;
  CHECK(AerogelStressYieldLaw::stress(k, 0.03, 100e6, s, c_max) == Approx(100e6 * (0.02 - 0.3 * 0.01)));
}

TEST_CASE("bond law registry: lookup by name, unknown names are refused", "[bond_law]") {
  CHECK(std::holds_alternative<AerogelLaw>(bond_law_named("aerogel")));
  CHECK(parameter_count(bond_law_named("aerogel_stress_yield")) == 3);
  CHECK_THROWS_WITH(bond_law_named("aerogle"), Catch::Contains("unknown bond law 'aerogle'") &&
                                                   Catch::Contains("'aerogel'"));
}

TEST_CASE("one bond along elastic -> softening -> collapse -> pull-back -> re-compression matches the closed form",
          "[bond_law]") {
  auto params = GENERATE(std::vector<double>{0.0352, -0.3, 30.0}, std::vector<double>{0.05, -1.5, 3.0});
  const ClosedFormAerogel law{params[0], params[1], params[2], 100e6};
  const double c_col = law.eps_y * (1.0 - 1.0 / law.beta);
  Scene s = test::bonded_pair();
  s.bond_law = AerogelLaw{params[0], params[1], params[2]};
  s.particles.prescribed = {1, 1};
  const std::vector<Waypoint> path = {
      {-0.01, 100},               // tension, elastic
      {law.eps_y * 0.6, 200},     // elastic compression
      {law.eps_y + 0.6 * (c_col - law.eps_y), 200},  // into softening
      {law.eps_y + 0.2 * (c_col - law.eps_y), 100},  // softening retraced (path independent)
      {c_col * 0.97, 200},        // close to collapse
      {c_col * 1.12, 200},        // collapse
      {c_col * 1.03, 150},        // pull back: interlocking tension alpha k_n
      {c_col * 1.08, 100},        // re-compression towards c_max: tension falls
      {c_col * 1.25, 200},        // beyond the previous c_max: no force
      {c_col * 0.9, 200},         // pull back from the new c_max
  };
  double worst = 0.0;
  int collapsed_at = -1;
  check_path(s, law, path, &worst, &collapsed_at);
  CHECK(worst <= 1e-12);
  // Collapse happens within the segment that crosses c_col.
  CHECK(collapsed_at > 100 + 200 + 200 + 100 + 200);
  CHECK(collapsed_at < 100 + 200 + 200 + 100 + 200 + 200);
}
