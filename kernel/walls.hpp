#pragma once
// Rigid walls that move with a prescribed velocity: infinite planes (platform, punch) and finite solid cylinders
// (bending supports and punch). Particles interact with them through Hertz-Mindlin contacts.
#include <string>

#include "kernel/vec3.hpp"

namespace aerobpm {

enum class WallShape { plane, cylinder };

// Steel, the material of every wall unless an experiment's config gives another (the paper's rig: a steel platform
// and punch; the bending supports alike). The experiments declare their walls' keys with these defaults.
inline constexpr double kSteelYoungsModulus = 210e9;  // Pa
inline constexpr double kSteelPoisson = 0.3;

struct Wall {
  WallShape shape = WallShape::plane;
  std::string name;
  Vec3 point = Vec3::Zero();      // plane: a point on it; cylinder: centre of its axis
  Vec3 direction = Vec3::UnitZ();  // plane: unit normal towards the particles; cylinder: unit axis
  double radius = 0.0;             // cylinder
  double half_length = 0.0;        // cylinder
  Vec3 velocity = Vec3::Zero();    // m/s, prescribed
  double youngs_modulus = kSteelYoungsModulus;  // Pa, enters the Hertz-Mindlin E* and G* and so the time step
  double poisson = kSteelPoisson;
  Vec3 force = Vec3::Zero();       // N, total force the particles exert on the wall (last force evaluation)

  static Wall plane(std::string name, const Vec3& point, const Vec3& normal);
  static Wall cylinder(std::string name, const Vec3& centre, const Vec3& axis, double radius, double length);
};

// Nearest-surface geometry of a sphere centre x against a wall.
struct WallGeometry {
  double distance;  // signed distance from the surface to x (negative: x is inside the solid)
  Vec3 normal;      // unit, from the surface towards x
  double curvature_radius;  // radius of the surface at the nearest point across the contact: 0 = edge, inf = flat
};
WallGeometry wall_geometry(const Wall& wall, const Vec3& x);

// Equivalent Hertz radius of a sphere of radius r against that surface (sqrt of the principal radii product).
double wall_contact_radius(const WallGeometry& g, double r);

}  // namespace aerobpm
