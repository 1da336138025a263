#include "specimen/bonding.hpp"

#include <algorithm>
#include <stdexcept>

#include "kernel/cell_grid.hpp"
#include "kernel/parallel.hpp"

namespace aerobpm {

namespace {
// Partners j > i of particle i closer than the threshold, in ascending order, appended to out.
template <class Out>
void partners(std::span<const Vec3> x, std::uint32_t i, double threshold, const CellGrid& grid, Out out) {
  const double t2 = threshold * threshold;
  grid.for_each_near(x[i], [&](std::uint32_t j) {
    if (j > i && (x[i] - x[j]).squaredNorm() < t2) out(j);
  });
}
}  // namespace

std::vector<IndexPair> pairs_closer_than(std::span<const Vec3> x, double threshold) {
  if (!(threshold > 0.0)) throw std::invalid_argument("pairs_closer_than: the threshold must be > 0");
  CellGrid grid;
  grid.build(x, threshold);
  const std::int64_t n = static_cast<std::int64_t>(x.size());
  const bool parallel = x.size() >= kParallelThreshold;
  // Two passes (count, then fill at prefix-sum offsets) give each particle its own slice: no locks, and the
  // result does not depend on the thread schedule.
  std::vector<std::size_t> start(x.size() + 1, 0);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    partners(x, static_cast<std::uint32_t>(i), threshold, grid, [&](std::uint32_t) { ++c; });
    start[i + 1] = c;
  }
  for (std::size_t i = 0; i < x.size(); ++i) start[i + 1] += start[i];
  std::vector<IndexPair> out(start.back());
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto pi = static_cast<std::uint32_t>(i);
    std::size_t k = start[i];
    partners(x, pi, threshold, grid, [&](std::uint32_t j) { out[k++] = {pi, j}; });
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(start[i]), out.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return out;
}

void add_bonds(const Particles& p, std::span<const IndexPair> pairs, double bond_radius, double e, double nu,
               Bonds& bonds) {
  bonds.reserve(bonds.size() + pairs.size());
  for (const auto& [i, j] : pairs) {
    const double r = std::min({bond_radius, p.radius[i], p.radius[j]});
    bonds.add(i, j, (p.position[i] - p.position[j]).norm(), r, e, nu);
  }
}

}  // namespace aerobpm
