#pragma once
// Geometry of the specimen cylinder: axial/transverse coordinates, volume, containment. The axis is z for a
// vertical cylinder and x for a horizontal one; the base centre is the origin (see CylinderShape).
#include "kernel/vec3.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

double cylinder_volume(const CylinderShape& c);

// Coordinate along the axis, in [0, length] for points inside.
double axial_coordinate(const CylinderShape& c, const Vec3& x);
// Component of x perpendicular to the axis (the axis passes through the origin).
Vec3 radial_offset(const CylinderShape& c, const Vec3& x);
// The point with the given axial coordinate and transverse coordinates (u, v), u and v along the two other axes
// in cyclic order (x, y for a vertical cylinder; y, z for a horizontal one).
Vec3 cylinder_point(const CylinderShape& c, double axial, double u, double v);
Vec3 cylinder_axis(const CylinderShape& c);

// How far a sphere (centre x, radius r) sticks out of the cylinder through its mantle or its end faces;
// <= 0 when the sphere lies inside.
double protrusion(const CylinderShape& c, const Vec3& x, double r);
// Distance from x to the nearest point of the cylinder surface (positive inside).
double depth_below_surface(const CylinderShape& c, const Vec3& x);

// The cylinder through which the centres of spheres of radius r may move so the spheres stay inside c.
CylinderShape centre_domain(const CylinderShape& c, double r);
// Moves x onto the nearest point of the domain if it lies outside (the domain of centre_domain, whose
// axial range is [offset, offset + length]).
Vec3 project_into(const CylinderShape& domain, double axial_offset, const Vec3& x);
// Mirrors a point outside the mantle of the domain back inside by as much as it lies outside (a point at distance
// R + o from the axis goes to R - o); points within the mantle's radius are returned unchanged.
Vec3 mirror_through_mantle(const CylinderShape& domain, const Vec3& x);

}  // namespace aerobpm
