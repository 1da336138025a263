// The elastic beam part of the bond: bending and torsion stiffness, and objectivity under rigid rotation.
#include <catch2/catch.hpp>

#include <numbers>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
struct BeamRef {
  double kn, kb, ktw;
};
BeamRef beam_reference(const Scene& s) {
  const double r = s.bonds.radius[0], l0 = s.bonds.length0[0], e = s.bonds.youngs_modulus[0];
  const double g = e / (2.0 * (1.0 + s.bonds.poisson[0]));
  const double area = std::numbers::pi * r * r, inertia = std::numbers::pi * r * r * r * r / 4.0;
  return {e * area / l0, e * inertia / l0, g * 2.0 * inertia / l0};
}

Scene prescribed_pair() {
  Scene s = test::bonded_pair();
  s.bond_law = LinearElasticLaw{};
  s.particles.prescribed = {1, 1};
  return s;
}

// Turns both particles in opposite senses about `axis` until their relative rotation is `angle`.
Vec3 moment_after_relative_rotation(const Vec3& axis, double angle) {
  Simulation sim(prescribed_pair());
  const int steps = 100;
  const double w = angle / (2.0 * steps * sim.time_step());
  for (int k = 0; k < steps; ++k) {
    sim.particles().angular_velocity[0] = -w * axis;
    sim.particles().angular_velocity[1] = w * axis;
    REQUIRE(sim.time_step() == Approx(sim.time_step()));
    sim.step();
  }
  CHECK(sim.particles().force[1].norm() == 0.0);
  CHECK((sim.particles().moment[0] + sim.particles().moment[1]).norm() <= 1e-15 * sim.particles().moment[1].norm());
  return sim.particles().moment[1];
}

Vec3 rotate(const Vec3& axis, double angle, const Vec3& v) { return Eigen::AngleAxisd(angle, axis) * v; }

// Rotates the pair rigidly about `axis` through its centre by `total` radians in `steps` steps, with chord
// velocities (so the positions are exactly those of the rotation) and the matching angular velocity.
// Returns the largest |force| and |moment| on particle 1 during the rotation.
void rigid_rotation(Simulation& sim, const Vec3& axis, double total, int steps, double* f_max, double* m_max) {
  auto& p = sim.particles();
  const Vec3 centre = 0.5 * (p.position[0] + p.position[1]);
  const Vec3 r0 = p.position[0] - centre, r1 = p.position[1] - centre;
  const double dt = sim.time_step();
  const double omega = total / (steps * dt);
  *f_max = *m_max = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double a = total * k / steps;
    p.velocity[0] = (centre + rotate(axis, a, r0) - p.position[0]) / dt;
    p.velocity[1] = (centre + rotate(axis, a, r1) - p.position[1]) / dt;
    p.angular_velocity[0] = p.angular_velocity[1] = omega * axis;
    REQUIRE(sim.time_step() == dt);
    sim.step();
    *f_max = std::max(*f_max, p.force[1].norm());
    *m_max = std::max({*m_max, p.moment[0].norm(), p.moment[1].norm()});
  }
}
}  // namespace

TEST_CASE("small bending and torsion give E I / L0 and G J / L0", "[beam]") {
  const BeamRef ref = beam_reference(prescribed_pair());
  const double angle = 1e-4;
  const Vec3 bend = moment_after_relative_rotation(Vec3::UnitZ(), angle);
  CHECK(test::relative_error(-bend.z(), ref.kb * angle) <= 1e-6);
  CHECK(std::abs(bend.x()) + std::abs(bend.y()) <= 1e-9 * std::abs(bend.z()));
  const Vec3 twist = moment_after_relative_rotation(Vec3::UnitX(), angle);
  CHECK(test::relative_error(-twist.x(), ref.ktw * angle) <= 1e-6);
  CHECK(std::abs(twist.y()) + std::abs(twist.z()) <= 1e-9 * std::abs(twist.x()));
}

TEST_CASE("a rigid rotation of an unloaded pair (90 deg in 1000 steps) creates no load", "[beam]") {
  const Vec3 axis = GENERATE(Vec3(0, 0, 1), Vec3(0.3, 0.5, 0.8).normalized(), Vec3(1, 0, 0));
  Simulation sim(prescribed_pair());
  const BeamRef ref = beam_reference(sim.scene());
  const double f_axial = ref.kn * 0.01 * sim.bonds().length0[0];  // what a 1 % axial strain produces
  double f_max = 0.0, m_max = 0.0;
  rigid_rotation(sim, axis, 0.5 * std::numbers::pi, 1000, &f_max, &m_max);
  CHECK(f_max <= 1e-6 * f_axial);
  CHECK(m_max <= 1e-6 * f_axial * sim.bonds().length0[0]);
  CHECK(std::abs(sim.bonds().torsion_moment[0]) <= 1e-6 * f_axial * sim.bonds().length0[0]);
}

TEST_CASE("the stored beam load turns with a rigid rotation of a loaded pair", "[beam]") {
  Simulation sim(prescribed_pair());
  auto& p = sim.particles();
  // Load the bond in shear, bending and torsion: move particle 1 sideways and twist and bend it a little.
  const double dt = sim.time_step();
  for (int k = 0; k < 50; ++k) {
    p.velocity[1] = Vec3(0.0, 2e-7, 1e-7) / (50 * dt);
    p.angular_velocity[1] = Vec3(1e-3, 2e-4, -3e-4) / (50 * dt);
    sim.step();
  }
  p.velocity[1].setZero(), p.angular_velocity[1].setZero();
  sim.step();
  const Vec3 f0 = p.force[1], m0 = p.moment[1];
  REQUIRE(f0.norm() > 0.0);
  const Vec3 axis = Vec3(0.3, 0.5, 0.8).normalized();
  double f_max = 0.0, m_max = 0.0;
  rigid_rotation(sim, axis, 0.5 * std::numbers::pi, 1000, &f_max, &m_max);
  const Vec3 f_expected = rotate(axis, 0.5 * std::numbers::pi, f0);
  const Vec3 m_expected = rotate(axis, 0.5 * std::numbers::pi, m0);
  CHECK((p.force[1] - f_expected).norm() <= 1e-6 * f0.norm());
  CHECK((p.moment[1] - m_expected).norm() <= 1e-6 * m0.norm());
}
