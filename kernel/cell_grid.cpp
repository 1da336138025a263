#include "kernel/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerobpm {

void CellGrid::build(std::span<const Vec3> points, double cell_size, std::size_t max_cells) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("CellGrid: cell size must be > 0");
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (!points.empty()) lo = hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!lo.allFinite() || !hi.allFinite()) throw std::runtime_error("CellGrid: non-finite point");
  const Vec3 extent = hi - lo;
  if (!extent.allFinite()) throw std::runtime_error("CellGrid: the points span more than the largest double");
  if (max_cells == 0) max_cells = std::max<std::size_t>(64, 4 * points.size());
  size_ = cell_size;
  // Counted in double: a fine grid over a wide box has more cells per axis than an int holds.
  const auto cells = [&](int k) { return std::floor(extent[k] / size_) + 1.0; };
  while (cells(0) * cells(1) * cells(2) > static_cast<double>(max_cells))
    size_ *= 1.5;  // a few far-flung points must not blow up the memory
  for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(cells(k));
  origin_ = lo;
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(ncell + 1, 0);
  std::vector<std::uint32_t> cell(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = cell_of(points[i]);
    cell[i] = static_cast<std::uint32_t>(index(c[0], c[1], c[2]));
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  sorted_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) sorted_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
}

std::array<int, 3> CellGrid::cell_of(const Vec3& p) const {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) {
    const double f = std::floor((p[k] - origin_[k]) / size_);
    c[k] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[k] - 1)));
  }
  return c;
}

}  // namespace aerobpm
