#include "kernel/walls.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace aerobpm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 unit(const Vec3& v, const char* what) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument(std::string(what) + " must be a non-zero vector");
  return v / n;
}

// Any unit vector perpendicular to a (for points on the axis itself).
Vec3 any_perpendicular(const Vec3& a) {
  const Vec3 t = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (t - t.dot(a) * a).normalized();
}
}  // namespace

Wall Wall::plane(std::string name, const Vec3& point, const Vec3& normal) {
  Wall w;
  w.shape = WallShape::plane;
  w.name = std::move(name);
  w.point = point;
  w.direction = unit(normal, "plane normal");
  return w;
}

Wall Wall::cylinder(std::string name, const Vec3& centre, const Vec3& axis, double radius, double length) {
  if (!(radius > 0.0) || !(length > 0.0)) throw std::invalid_argument("cylinder radius and length must be > 0");
  Wall w;
  w.shape = WallShape::cylinder;
  w.name = std::move(name);
  w.point = centre;
  w.direction = unit(axis, "cylinder axis");
  w.radius = radius;
  w.half_length = 0.5 * length;
  return w;
}

WallGeometry wall_geometry(const Wall& w, const Vec3& x) {
  const Vec3 rel = x - w.point;
  if (w.shape == WallShape::plane) return {rel.dot(w.direction), w.direction, kInf};

  const Vec3& a = w.direction;
  const double s = rel.dot(a);
  const Vec3 radial = rel - s * a;
  const double rho = radial.norm();
  const Vec3 er = rho > 0.0 ? Vec3(radial / rho) : any_perpendicular(a);
  const double side = s >= 0.0 ? 1.0 : -1.0;
  const double beyond_end = std::abs(s) - w.half_length;  // > 0: past an end face
  const double beyond_side = rho - w.radius;              // > 0: outside the lateral surface

  if (beyond_end <= 0.0 && beyond_side >= 0.0) return {beyond_side, er, w.radius};       // lateral surface
  if (beyond_end > 0.0 && beyond_side <= 0.0) return {beyond_end, side * a, kInf};       // flat end face
  if (beyond_end > 0.0 && beyond_side > 0.0) {                                           // circular rim
    const Vec3 rim = w.point + side * w.half_length * a + w.radius * er;
    const Vec3 d = x - rim;
    const double dist = d.norm();
    return {dist, d / dist, 0.0};
  }
  // Centre inside the solid: leave through the nearer surface.
  if (-beyond_side < -beyond_end) return {beyond_side, er, w.radius};
  return {beyond_end, side * a, kInf};
}

double wall_contact_radius(const WallGeometry& g, double r) {
  if (g.curvature_radius == kInf) return r;     // sphere on a plane
  if (g.curvature_radius == 0.0) return r;      // sphere on an edge: approximated by the sphere radius
  // Sphere on a convex cylinder: principal relative curvatures 1/r + 1/R (across) and 1/r (along).
  return 1.0 / std::sqrt((1.0 / r + 1.0 / g.curvature_radius) / r);
}

}  // namespace aerobpm
