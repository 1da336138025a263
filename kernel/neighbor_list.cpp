#include "kernel/neighbor_list.hpp"

#include "kernel/parallel.hpp"

#include <algorithm>

namespace aerobpm {

namespace {
// Builds the transposed incidence (pairs by their second particle) by counting sort, so each list is ascending.
void build_transpose(std::size_t n, PairList& out) {
  out.by_second_start.assign(n + 1, 0);
  for (auto j : out.second) ++out.by_second_start[j + 1];
  for (std::size_t p = 0; p < n; ++p) out.by_second_start[p + 1] += out.by_second_start[p];
  out.by_second.resize(out.size());
  std::vector<std::uint32_t> fill(out.by_second_start.begin(), out.by_second_start.end() - 1);
  for (std::size_t k = 0; k < out.size(); ++k) out.by_second[fill[out.second[k]]++] = static_cast<std::uint32_t>(k);
}
}  // namespace

void build_pair_list(std::span<const Vec3> x, std::span<const double> r, double skin, CellGrid& grid,
                     PairList& out) {
  const std::size_t n = x.size();
  double r_max = 0.0;
  for (double ri : r) r_max = std::max(r_max, ri);
  grid.build(x, 2.0 * r_max + skin);

  // Pass 1 counts, pass 2 fills: each particle writes only its own range, so the list is thread-count
  // independent.
  std::vector<std::uint32_t> count(n + 1, 0);
  auto visit = [&](std::size_t i, auto&& emit) {
    grid.for_each_near(x[i], [&](std::uint32_t j) {
      if (j <= i) return;
      const double cut = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < cut * cut) emit(j);
    });
  };
#pragma omp parallel for schedule(dynamic, 256) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    visit(i, [&](std::uint32_t) { ++c; });
    count[i + 1] = c;
  }
  out.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] = out.start[i] + count[i + 1];
  out.first.resize(out.start[n]);
  out.second.resize(out.start[n]);
#pragma omp parallel for schedule(dynamic, 256) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = out.start[i];
    visit(i, [&](std::uint32_t j) { out.second[k++] = j; });
    std::sort(out.second.begin() + out.start[i], out.second.begin() + k);
    std::fill(out.first.begin() + out.start[i], out.first.begin() + k, static_cast<std::uint32_t>(i));
  }
  build_transpose(n, out);
}

void filter_pair_list(const PairList& verlet, std::span<const Vec3> x, std::span<const double> r, double gap,
                      PairList& out, std::vector<std::uint32_t>& from) {
  const std::size_t n = x.size();
  auto near = [&](std::uint32_t k) {
    const std::uint32_t i = verlet.first[k], j = verlet.second[k];
    const double cut = r[i] + r[j] + gap;
    return (x[j] - x[i]).squaredNorm() < cut * cut;
  };
  // Count, then fill: each particle writes only its own range, as in build_pair_list.
  out.start.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for (std::uint32_t k = verlet.start[i]; k < verlet.start[i + 1]; ++k) c += near(k);
    out.start[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] += out.start[i];
  out.first.resize(out.start[n]);
  out.second.resize(out.start[n]);
  from.resize(out.start[n]);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t o = out.start[i];
    for (std::uint32_t k = verlet.start[i]; k < verlet.start[i + 1]; ++k)
      if (near(k)) out.first[o] = verlet.first[k], out.second[o] = verlet.second[k], from[o++] = k;
  }
  build_transpose(n, out);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(std::span<const Vec3> x,
                                                                         std::span<const double> r, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const double cut = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < cut * cut) pairs.emplace_back(i, j);
    }
  return pairs;
}

void build_wall_pair_list(std::span<const Vec3> x, std::span<const double> r, std::span<const Wall> walls,
                          double skin, WallPairList& out) {
  const std::size_t n = x.size();
  out.particle.clear();
  out.wall.clear();
  out.start.assign(n + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t w = 0; w < walls.size(); ++w) {
      if (wall_geometry(walls[w], x[i]).distance < r[i] + skin) {
        out.particle.push_back(i);
        out.wall.push_back(w);
      }
    }
    out.start[i + 1] = static_cast<std::uint32_t>(out.particle.size());
  }
}

}  // namespace aerobpm
