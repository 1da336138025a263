#include "specimen/cylinder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace aerobpm {

double cylinder_volume(const CylinderShape& c) { return std::numbers::pi * c.radius() * c.radius() * c.length; }

Vec3 cylinder_axis(const CylinderShape& c) { return c.horizontal ? Vec3::UnitX() : Vec3::UnitZ(); }

double axial_coordinate(const CylinderShape& c, const Vec3& x) { return c.horizontal ? x.x() : x.z(); }

Vec3 radial_offset(const CylinderShape& c, const Vec3& x) {
  return c.horizontal ? Vec3(0.0, x.y(), x.z()) : Vec3(x.x(), x.y(), 0.0);
}

Vec3 cylinder_point(const CylinderShape& c, double axial, double u, double v) {
  return c.horizontal ? Vec3(axial, u, v) : Vec3(u, v, axial);
}

double protrusion(const CylinderShape& c, const Vec3& x, double r) {
  const double rho = radial_offset(c, x).norm();
  const double a = axial_coordinate(c, x);
  return std::max({rho + r - c.radius(), r - a, a + r - c.length});
}

double depth_below_surface(const CylinderShape& c, const Vec3& x) {
  return -protrusion(c, x, 0.0);
}

CylinderShape centre_domain(const CylinderShape& c, double r) {
  return CylinderShape{c.diameter - 2.0 * r, c.length - 2.0 * r, c.horizontal};
}

Vec3 project_into(const CylinderShape& d, double offset, const Vec3& x) {
  const Vec3 radial = radial_offset(d, x);
  const double rho = radial.norm();
  const double a = std::clamp(axial_coordinate(d, x), offset, offset + d.length);
  // Scaling the radial part keeps the point on its ray from the axis: the nearest point of the mantle.
  const Vec3 rad = rho > d.radius() ? Vec3(radial * (d.radius() / rho)) : radial;
  return rad + a * cylinder_axis(d);
}

Vec3 mirror_through_mantle(const CylinderShape& d, const Vec3& x) {
  const Vec3 radial = radial_offset(d, x);
  const double rho = radial.norm();
  if (rho <= d.radius()) return x;
  return x + radial * ((2.0 * d.radius() - rho) / rho - 1.0);
}

}  // namespace aerobpm
