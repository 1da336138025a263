#pragma once
// Verlet lists: candidate particle pairs and particle-wall pairs within the contact distance plus a skin.
// The simulation rebuilds the pair list when a pair it left out may have come into touch (list_drift.hpp), the
// wall list when a particle or a wall has moved more than half the skin since its build.
#include <cstdint>
#include <span>
#include <vector>

#include "kernel/cell_grid.hpp"
#include "kernel/vec3.hpp"
#include "kernel/walls.hpp"

namespace aerobpm {

// Pairs (first < second), sorted by first then second. CSR by first, plus the transposed incidence by second.
struct PairList {
  std::vector<std::uint32_t> first, second;
  std::vector<std::uint32_t> start;            // size n+1: pairs with first == i are [start[i], start[i+1])
  std::vector<std::uint32_t> by_second_start;  // size n+1
  std::vector<std::uint32_t> by_second;        // pair indices with second == p, ascending
  std::size_t size() const { return first.size(); }
};

// All pairs with |x_i - x_j| < r_i + r_j + skin. Deterministic for any thread count.
void build_pair_list(std::span<const Vec3> x, std::span<const double> r, double skin, CellGrid& grid,
                     PairList& out);

// The pairs of `verlet` with |x_i - x_j| < r_i + r_j + gap, in the same order; from[k] is the index in `verlet`
// of the pair k of `out`. A subset of a Verlet list built with a skin >= gap holds every pair within gap as long
// as no pair has closed by the skin since that build (list_drift.hpp).
void filter_pair_list(const PairList& verlet, std::span<const Vec3> x, std::span<const double> r, double gap,
                      PairList& out, std::vector<std::uint32_t>& from);

// The same by brute force, O(n^2): the reference of the tests.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(std::span<const Vec3> x,
                                                                         std::span<const double> r, double skin);

// Particle-wall candidates with wall distance < r + skin, sorted by particle then wall; CSR by particle.
struct WallPairList {
  std::vector<std::uint32_t> particle, wall;
  std::vector<std::uint32_t> start;  // size n+1
  std::size_t size() const { return particle.size(); }
};
void build_wall_pair_list(std::span<const Vec3> x, std::span<const double> r, std::span<const Wall> walls,
                          double skin, WallPairList& out);

}  // namespace aerobpm
