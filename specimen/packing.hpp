#pragma once
// Force-biased packing of equal spheres in a cylinder (first stage of the generator, docs/specimen.md): random
// placement, then every sphere is shifted along the sum of its overlap "forces" until the largest overlap is below
// a tolerance. If max_iterations sweeps do not get there, a second pass of as many sweeps starts again from the
// same placement with a mirroring mantle (see pack_spheres in packing.cpp).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kernel/vec3.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

class CellGrid;

struct PackingProblem {
  CylinderShape container;   // the spheres of radius wall_radius must lie inside it
  std::size_t count = 0;
  double radius = 0.0;       // m, (inflated) radius of the pair overlaps
  double wall_radius = 0.0;  // m, radius the wall acts on: the final radius, so the shrunk spheres touch it
  double overlap_tolerance = 1e-3;  // stop when every pair overlap is below this fraction of radius
  int max_iterations = 20000;  // sweeps per pass
  double relaxation = 1.0;   // fraction of the summed half-overlaps a sphere moves per iteration
  double momentum = 0.9;     // fraction of its previous move a sphere repeats (heavy-ball acceleration)
  int stall_window = 200;    // sweeps without a 1 % drop of the overlap energy before a shake
  double shake = 0.1;        // random displacement of a shake, fraction of radius (per coordinate, at most)
  std::uint64_t seed = 1;
};

struct PackingResult {
  std::vector<Vec3> position;
  int iterations = 0;          // overlap evaluations done, both passes
  double max_overlap = 0.0;    // largest pair overlap of the returned positions, relative to radius
  int shakes = 0;              // random displacements applied to break jammed arches (see packing.cpp)
  int passes = 1;              // 2: the absorbing wall did not converge, a mirroring-mantle pass followed
  bool converged = false;
};

// Deterministic for a given problem, whatever the number of OpenMP threads.
PackingResult pack_spheres(const PackingProblem& problem);

// Uniformly random centres in the domain of spheres of radius wall_radius inside the container
// (std::mt19937_64 with our own conversion to doubles, so the stream does not depend on the standard library).
std::vector<Vec3> random_centres(const CylinderShape& container, double wall_radius, std::size_t count,
                                 std::uint64_t seed);

// Largest pair overlap 2r - d over all pairs (0 if none), absolute; grid is scratch space.
double largest_overlap(std::span<const Vec3> x, double radius, CellGrid& grid);

}  // namespace aerobpm
