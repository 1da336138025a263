// Sphere-wall geometry against hand-computed cases: planes, and a finite cylinder's mantle, end faces and rim;
// and the Hertz force of a sphere pressed onto a wall.
#include <catch2/catch.hpp>

#include <cmath>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
// Unit cylinder along y: radius 1, length 4 (ends at y = -2 and y = +2), centred at the origin.
const Wall kCylinder = Wall::cylinder("c", Vec3::Zero(), Vec3::UnitY(), 1.0, 4.0);

void check_geometry(const Vec3& x, double distance, const Vec3& normal) {
  const WallGeometry g = wall_geometry(kCylinder, x);
  INFO("point " << x.transpose());
  CHECK(g.distance == Approx(distance).margin(1e-14));
  CHECK((g.normal - normal).norm() <= 1e-14);
}
}  // namespace

TEST_CASE("plane: signed distance along its normal", "[walls]") {
  const Wall w = Wall::plane("p", Vec3(0, 0, 1), Vec3(0, 0, 2));  // normal is normalised
  const WallGeometry g = wall_geometry(w, Vec3(1, 2, 3));
  CHECK(g.distance == 2.0);
  CHECK(g.normal == Vec3::UnitZ());
  CHECK(wall_geometry(w, Vec3(5, 5, 0.5)).distance == -0.5);
  CHECK(wall_contact_radius(g, 0.3) == 0.3);
}

TEST_CASE("cylinder: mantle, end faces, rim and points inside", "[walls]") {
  check_geometry(Vec3(0, 0.5, 3), 2.0, Vec3::UnitZ());                              // beside the mantle
  check_geometry(Vec3(3, -1.5, 4), 4.0, Vec3(0.6, 0, 0.8));                         // mantle, oblique
  check_geometry(Vec3(0, 5, 0.5), 3.0, Vec3::UnitY());                              // beyond the +y end face
  check_geometry(Vec3(0.3, -2.5, 0), 0.5, -Vec3::UnitY());                          // beyond the -y end face
  check_geometry(Vec3(0, 5, 4), 3.0 * std::sqrt(2.0), Vec3(0, 1, 1).normalized());  // off the rim at (0, 2, 1)
  check_geometry(Vec3(0, 1.9, 0.5), -0.1, Vec3::UnitY());                           // inside, near the end face
  check_geometry(Vec3(0, 0, 0.9), -0.1, Vec3::UnitZ());                             // inside, near the mantle
  // Hertz radius against the mantle: principal relative curvatures 1/r + 1/R and 1/r.
  const WallGeometry g = wall_geometry(kCylinder, Vec3(0, 0, 1.5));
  CHECK(wall_contact_radius(g, 1.0) == Approx(1.0 / std::sqrt(2.0)));
  CHECK(wall_contact_radius(wall_geometry(kCylinder, Vec3(0, 3, 0)), 0.4) == 0.4);  // flat end face
}

TEST_CASE("cylinder with a tilted axis: distances follow the axis", "[walls]") {
  const Vec3 axis = Vec3(1, 1, 0).normalized();
  const Wall w = Wall::cylinder("t", Vec3(1, 1, 1), axis, 0.5, 10.0);
  const Vec3 across = Vec3(1, -1, 0).normalized();
  const WallGeometry g = wall_geometry(w, Vec3(1, 1, 1) + 2.0 * axis + 1.5 * across);
  CHECK(g.distance == Approx(1.0));
  CHECK((g.normal - across).norm() <= 1e-12);
}

TEST_CASE("a sphere pressed onto a plane and onto a cylinder feels the Hertz force of its contact radius", "[walls]") {
  const test::TestMaterial m;
  const double delta = 0.02 * m.radius;
  for (bool on_cylinder : {false, true}) {
    Scene s;
    s.particles.add(Vec3(0, 0, m.radius - delta + (on_cylinder ? 1e-3 : 0.0)), m.radius, m.density, m.particle_e,
                    m.poisson);
    s.particles.prescribed = {1};
    s.walls.push_back(on_cylinder ? Wall::cylinder("support", Vec3::Zero(), Vec3::UnitY(), 1e-3, 0.02)
                                  : Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ()));
    s.effects.particle_contacts = false;
    Simulation sim(s);
    const double e_star = effective_youngs(m.particle_e, m.poisson, s.walls[0].youngs_modulus, s.walls[0].poisson);
    const double radius = on_cylinder ? 1.0 / std::sqrt((1.0 / m.radius + 1.0 / 1e-3) / m.radius) : m.radius;
    const double expected = 4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(delta, 1.5);
    CHECK(sim.particles().force[0].z() == Approx(expected).epsilon(1e-9));
    CHECK(sim.scene().walls[0].force.z() == Approx(-expected).epsilon(1e-9));  // the wall feels the reaction
  }
}
