#include "calibrate/global_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace aerobpm {

namespace {
// splitmix64: a tiny generator whose sequence is fixed by its definition (std::mt19937_64 is too, but the
// standard distributions are not, and a design must be the same on every machine).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::size_t below(std::size_t n) { return std::size_t(next() % n); }
};

std::vector<std::vector<double>> one_hypercube(std::size_t points, std::size_t dims, SplitMix64& rng) {
  std::vector<std::vector<double>> x(points, std::vector<double>(dims));
  std::vector<std::size_t> strata(points);
  for (std::size_t d = 0; d < dims; ++d) {
    std::iota(strata.begin(), strata.end(), 0);
    for (std::size_t i = points; i > 1; --i) std::swap(strata[i - 1], strata[rng.below(i)]);  // Fisher-Yates
    for (std::size_t i = 0; i < points; ++i) x[i][d] = (double(strata[i]) + rng.uniform()) / double(points);
  }
  return x;
}

double smallest_distance(const std::vector<std::vector<double>>& x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      double d2 = 0.0;
      for (std::size_t d = 0; d < x[i].size(); ++d) d2 += (x[i][d] - x[j][d]) * (x[i][d] - x[j][d]);
      best = std::min(best, d2);
    }
  return std::sqrt(best);
}

bool log_scale(double lower, double upper) {
  const double a = std::abs(lower), b = std::abs(upper);
  return lower * upper > 0.0 && std::max(a, b) > 10.0 * std::min(a, b);
}
}  // namespace

std::vector<std::vector<double>> latin_hypercube(std::size_t points, std::size_t dims, std::uint64_t seed,
                                                 int candidates) {
  if (points == 0 || dims == 0) return {};
  SplitMix64 rng{seed};
  std::vector<std::vector<double>> best;
  double best_distance = -1.0;
  for (int c = 0; c < std::max(candidates, 1); ++c) {
    auto x = one_hypercube(points, dims, rng);
    const double d = points > 1 ? smallest_distance(x) : 0.0;
    if (d > best_distance) best_distance = d, best = std::move(x);
  }
  return best;
}

std::vector<double> map_to_box(const std::vector<double>& u, const std::vector<double>& lower,
                               const std::vector<double>& upper) {
  if (u.size() != lower.size() || u.size() != upper.size())
    throw std::invalid_argument("map_to_box: the point and the bounds differ in dimension");
  std::vector<double> x(u.size());
  for (std::size_t d = 0; d < u.size(); ++d) {
    const double a = lower[d], b = upper[d];
    x[d] = log_scale(a, b) ? std::copysign(std::exp(std::log(std::abs(a)) + u[d] * std::log(b / a)), a)
                           : a + u[d] * (b - a);
    x[d] = std::clamp(x[d], std::min(a, b), std::max(a, b));  // the exp/log round trip may step out by an ulp
  }
  return x;
}

std::vector<double> map_from_box(const std::vector<double>& x, const std::vector<double>& lower,
                                 const std::vector<double>& upper) {
  if (x.size() != lower.size() || x.size() != upper.size())
    throw std::invalid_argument("map_from_box: the point and the bounds differ in dimension");
  std::vector<double> u(x.size());
  for (std::size_t d = 0; d < x.size(); ++d) {
    const double a = lower[d], b = upper[d];
    u[d] = log_scale(a, b) ? std::log(x[d] / a) / std::log(b / a) : (x[d] - a) / (b - a);
    u[d] = std::clamp(u[d], 0.0, 1.0);
  }
  return u;
}

}  // namespace aerobpm
