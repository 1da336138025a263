#include "specimen/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace aerobpm {

namespace {
// Spreads the lowest 21 bits of v so that two zero bits separate consecutive ones.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

std::uint64_t quantize(double v, double lo, double hi) {
  constexpr double cells = 2097151.0;  // 2^21 - 1
  if (!(hi > lo)) return 0;
  const double q = std::floor((v - lo) / (hi - lo) * cells);
  return static_cast<std::uint64_t>(std::clamp(q, 0.0, cells));
}
}  // namespace

std::uint64_t morton_key(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return spread_bits(quantize(p.x(), lo.x(), hi.x())) | spread_bits(quantize(p.y(), lo.y(), hi.y())) << 1 |
         spread_bits(quantize(p.z(), lo.z(), hi.z())) << 2;
}

std::vector<std::uint32_t> morton_order(std::span<const Vec3> points) {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  if (!points.empty()) lo = hi = points[0];
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<std::uint64_t> key(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) key[i] = morton_key(points[i], lo, hi);
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  return order;
}

std::vector<std::uint32_t> bond_order(const Bonds& b) {
  std::vector<std::uint32_t> order(b.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    if (b.first[x] != b.first[y]) return b.first[x] < b.first[y];
    if (b.second[x] != b.second[y]) return b.second[x] < b.second[y];
    return x < y;
  });
  return order;
}

void sort_spatially(Particles& particles, Bonds& bonds) {
  const std::vector<std::uint32_t> order = morton_order(particles.position);
  std::vector<std::uint32_t> new_of_old(order.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = k;
  particles.permute(order);
  bonds.remap_particles(new_of_old);
  bonds.permute(bond_order(bonds));
}

}  // namespace aerobpm
