#pragma once
// Solid bond state as a structure of arrays, indexed by bond. Bonds are massless beams between two particles.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {

enum class BondStatus : std::uint8_t {
  intact = 0,     // elastic or softening branch of the normal law
  collapsed = 1,  // quasi-broken: no compressive normal force, interlocking tension below c_max
  broken = 2,     // removed by the optional tensile break strain: transmits nothing
};

struct Bonds {
  // Topology and geometry (constant during a run). first < second.
  std::vector<std::uint32_t> first, second;
  std::vector<double> length0;         // m, centre distance at creation
  std::vector<double> radius;          // m, cross-section A = pi r^2
  std::vector<double> youngs_modulus;  // Pa
  std::vector<double> poisson;         // -
  // Law state.
  std::vector<BondStatus> status;
  std::vector<double> max_compression;  // c_max = largest compressive strain reached (>= 0)
  // Beam state, kept consistent with the rotating bond axis. Stored as acting on particle `second`;
  // particle `first` receives the opposite force, bending and torsion moment.
  std::vector<Vec3> tangential_force;  // N, perpendicular to the axis
  std::vector<Vec3> bending_moment;    // N m, perpendicular to the axis
  std::vector<double> torsion_moment;  // N m, component along the axis (from first to second)

  std::size_t size() const { return first.size(); }
  std::size_t add(std::uint32_t i, std::uint32_t j, double l0, double r, double youngs_modulus_pa,
                  double poisson_ratio);
  void reserve(std::size_t n);
  // Reorders every array: position k takes bond order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Renames particle indices after the particles were permuted (new_of_old[old] = new), keeping first < second.
  void remap_particles(const std::vector<std::uint32_t>& new_of_old);
};

// Cross-section quantities of a circular beam.
struct BeamSection {
  double area, inertia, polar;  // A = pi r^2, I = pi r^4 / 4, J = 2 I
};
BeamSection beam_section(double radius);

}  // namespace aerobpm
