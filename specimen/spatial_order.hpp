#pragma once
// Cache-friendly order for the DEM kernel: particles along a Morton (Z-order) curve, so that neighbours in space
// are mostly neighbours in memory; bonds sorted by (first, second).
#include <cstdint>
#include <span>
#include <vector>

#include "kernel/bonds.hpp"
#include "kernel/particles.hpp"
#include "kernel/vec3.hpp"

namespace aerobpm {

// 63-bit Morton key of a point: 21 bits per axis over the box [lo, hi], x in the lowest bit of each triple.
std::uint64_t morton_key(const Vec3& p, const Vec3& lo, const Vec3& hi);

// order[k] = index of the point that goes to position k (ties by index, so the order is unique).
std::vector<std::uint32_t> morton_order(std::span<const Vec3> points);

// order[k] = bond that goes to position k, sorting by (first, second).
std::vector<std::uint32_t> bond_order(const Bonds& bonds);

// Reorders particles along the Morton curve, renames the bond ends accordingly and sorts the bonds.
void sort_spatially(Particles& particles, Bonds& bonds);

}  // namespace aerobpm
