#include "calibrate/cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerobpm {

double branch_value(const CurveBranch& b, double e, bool unloading) {
  if (b.empty()) return 0.0;
  // Strain ascending view of the branch (unloading branches are stored in order of travel, descending).
  auto strain = [&](std::size_t k) { return unloading ? b.strain[b.size() - 1 - k] : b.strain[k]; };
  auto stress = [&](std::size_t k) { return unloading ? b.stress[b.size() - 1 - k] : b.stress[k]; };
  const std::size_t n = b.size();
  if (e <= strain(0)) {
    if (unloading) return e < strain(0) ? 0.0 : stress(0);  // nothing below the residual strain
    return strain(0) > 0.0 ? stress(0) * e / strain(0) : stress(0);  // a loading branch starts from zero stress
  }
  if (e >= strain(n - 1)) return stress(n - 1);
  std::size_t lo = 0, hi = n - 1;  // binary search: strain(lo) <= e < strain(hi)
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (strain(mid) <= e ? lo : hi) = mid;
  }
  const double t = (e - strain(lo)) / (strain(hi) - strain(lo));
  return stress(lo) + t * (stress(hi) - stress(lo));
}

namespace {
double max_strain(const Curve& c) {
  double m = 0.0;
  for (double e : c.load.strain) m = std::max(m, e);
  for (double e : c.unload.strain) m = std::max(m, e);
  return m;
}

template <class F>
double trapezoid(double end, std::size_t points, F&& f) {
  if (points < 2) throw std::invalid_argument("the cost grid needs at least 2 points");
  const double h = end / double(points - 1);
  double sum = 0.5 * (f(0.0) + f(end));
  for (std::size_t k = 1; k + 1 < points; ++k) sum += f(h * double(k));
  return sum * h;
}
}  // namespace

CostTerms curve_distance(const Curve& m, const Curve& s, std::size_t points) {
  const double end = max_strain(m);
  CostTerms t;
  t.load = trapezoid(end, points, [&](double e) {
    return std::abs(branch_value(m.load, e, false) - branch_value(s.load, e, false));
  });
  t.unload = trapezoid(end, points, [&](double e) {
    return std::abs(branch_value(m.unload, e, true) - branch_value(s.unload, e, true));
  });
  return t;
}

double curve_area(const Curve& c, std::size_t points) {
  const double end = max_strain(c);
  return trapezoid(end, points, [&](double e) { return std::abs(branch_value(c.load, e, false)); }) +
         trapezoid(end, points, [&](double e) { return std::abs(branch_value(c.unload, e, true)); });
}

}  // namespace aerobpm
