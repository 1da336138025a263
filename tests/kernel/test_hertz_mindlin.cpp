// Hertz-Mindlin contacts between two spheres: the elastic force law and the restitution of a head-on collision.
#include <catch2/catch.hpp>

#include <cmath>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
Scene two_spheres(double gap, double speed, double restitution) {
  const test::TestMaterial m;
  Scene s;
  s.particles.add(Vec3(0, 0, 0), m.radius, m.density, m.particle_e, m.poisson);
  s.particles.add(Vec3(2 * m.radius + gap, 0, 0), m.radius, m.density, m.particle_e, m.poisson);
  s.particles.velocity[0] = Vec3(0.5 * speed, 0, 0);
  s.particles.velocity[1] = Vec3(-0.5 * speed, 0, 0);
  s.effects.wall_contacts = false;
  s.contact_law = ContactLaw{.sliding_friction = 0.1, .rolling_friction = 0.05, .restitution = restitution};
  return s;
}

// Hertz contact duration 2.87 (m*^2 / (R* E*^2 v))^(1/5).
double contact_duration(const Scene& s, double speed) {
  const auto& p = s.particles;
  const double m = 0.5 * p.mass[0], r = 0.5 * p.radius[0];
  const double e = effective_youngs(p.youngs_modulus[0], p.poisson[0], p.youngs_modulus[1], p.poisson[1]);
  return 2.87 * std::pow(m * m / (r * e * e * speed), 0.2);
}

double measured_restitution(double speed, double e) {
  Scene s = two_spheres(1e-7, speed, e);
  s.solver.max_time_step = contact_duration(s, speed) / 400.0;  // resolve the contact finely
  s.solver.time_step_interval = 1;
  Simulation sim(s);
  const double gap_time = 1e-7 / speed;
  const auto steps = static_cast<std::uint64_t>((gap_time + 3.0 * contact_duration(s, speed)) / sim.time_step());
  sim.advance(steps);
  REQUIRE(sim.active_contacts() == 0);  // separated again
  const auto& v = sim.particles().velocity;
  return (v[1].x() - v[0].x()) / speed;
}
}  // namespace

TEST_CASE("Hertz normal force equals (4/3) E* sqrt(R*) delta^(3/2)", "[contact]") {
  for (double rel : {1e-4, 1e-3, 1e-2, 0.05, 0.2}) {
    const test::TestMaterial m;
    const double delta = rel * m.radius;
    Scene s = two_spheres(-delta, 0.0, 0.5);
    s.particles.prescribed = {1, 1};
    Simulation sim(s);
    const double e_star = effective_youngs(m.particle_e, m.poisson, m.particle_e, m.poisson);
    const double expected = 4.0 / 3.0 * e_star * std::sqrt(0.5 * m.radius) * std::pow(delta, 1.5);
    CHECK(test::relative_error(sim.particles().force[1].x(), expected) <= 1e-9);
    CHECK(sim.particles().force[0].x() == -sim.particles().force[1].x());
  }
}

TEST_CASE("the damping mapping inverts the restitution of the dimensionless Hertz collision", "[contact]") {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double eta = hertz_damping_for_restitution(e);
    CHECK(hertz_restitution_for_damping(eta) == Approx(e).epsilon(1e-6));
  }
  CHECK(hertz_damping_for_restitution(1.0) == 0.0);
  CHECK_THROWS(hertz_damping_for_restitution(0.0));
  // The common formula 2 sqrt(5/6) zeta is measurably off once the normal force is clipped at zero (docs/contacts.md).
  const double e = 0.5, ln = std::log(e);
  const double eta_common = 2.0 * std::sqrt(5.0 / 6.0) * (-ln / std::sqrt(M_PI * M_PI + ln * ln));
  CHECK(std::abs(hertz_restitution_for_damping(eta_common) - e) > 0.02);
}

TEST_CASE("head-on restitution equals e and does not depend on the impact speed", "[contact]") {
  for (double e : {0.5, 0.8}) {
    double lo = 1.0, hi = 0.0;
    for (double speed : {0.05, 0.15, 0.5}) {
      const double got = measured_restitution(speed, e);
      CHECK(std::abs(got - e) <= 0.02 * e);
      lo = std::min(lo, got), hi = std::max(hi, got);
    }
    CHECK((hi - lo) <= 0.01 * e);
  }
}
