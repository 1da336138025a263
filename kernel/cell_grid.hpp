#pragma once
// A uniform cell grid over the bounding box of a point set, points sorted by cell (counting sort).
// Used by the Verlet list and by the specimen generator.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {

class CellGrid {
 public:
  // cell_size is a lower bound: cells grow when the box would need more than max_cells cells.
  void build(std::span<const Vec3> points, double cell_size, std::size_t max_cells = 0);

  // Calls f(j) for every point j in the 3x3x3 block of cells around position p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    const std::array<int, 3> c = cell_of(p);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c[2] + dz;
      if (z < 0 || z >= dims_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c[1] + dy;
        if (y < 0 || y >= dims_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c[0] + dx;
          if (x < 0 || x >= dims_[0]) continue;
          const std::size_t cell = index(x, y, z);
          for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) f(sorted_[k]);
        }
      }
    }
  }

  double cell_size() const { return size_; }
  std::array<int, 3> cell_of(const Vec3& p) const;

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
  }
  Vec3 origin_ = Vec3::Zero();
  double size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> start_;   // per cell, into sorted_ (size cells + 1)
  std::vector<std::uint32_t> sorted_;  // point indices grouped by cell
};

}  // namespace aerobpm
