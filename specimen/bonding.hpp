#pragma once
// Second stage of docs/model.md section 2: a bond between every pair of particles closer than a threshold.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "kernel/bonds.hpp"
#include "kernel/particles.hpp"
#include "kernel/vec3.hpp"

namespace aerobpm {

using IndexPair = std::pair<std::uint32_t, std::uint32_t>;

// Every pair (i < j) with centre distance |x_i - x_j| < threshold, sorted by (i, j). O(N) with a cell grid;
// deterministic for any thread count.
std::vector<IndexPair> pairs_closer_than(std::span<const Vec3> x, double threshold);

// Appends one bond per pair: radius min(bond_radius, r_i, r_j), L0 = the current centre distance, the given
// material, law state fresh (intact, no stored load).
void add_bonds(const Particles& particles, std::span<const IndexPair> pairs, double bond_radius,
               double youngs_modulus, double poisson, Bonds& bonds);

}  // namespace aerobpm
