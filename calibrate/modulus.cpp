#include "calibrate/modulus.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace aerobpm {

namespace {
struct Line {
  double slope, intercept;
  double at(double strain) const { return intercept + slope * strain; }
};
// The least-squares line through the loading points k in [first, last]; NaN for fewer than two distinct strains.
Line fit_line(const CurveBranch& b, std::size_t first, std::size_t last) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = first; k <= last; ++k) {
    const double x = b.strain[k], y = b.stress[k];
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double d = n * sxx - sx * sx;
  if (!(d > 0.0)) return {std::nan(""), std::nan("")};
  const double slope = (n * sxy - sx * sy) / d;
  return {slope, (sy - slope * sx) / n};
}
}  // namespace

double youngs_modulus(const Curve& c, const ModulusWindow& w) {
  const CurveBranch& b = c.load;
  std::size_t first = b.size(), last = 0, n = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.strain[k] < w.from || b.strain[k] > w.to) continue;
    first = std::min(first, k), last = k, ++n;
  }
  if (n < 3)
    throw std::invalid_argument(
        fmt::format("modulus: only {} loading points between strains {} and {} (need 3)", n, w.from, w.to));
  return fit_line(b, first, last).slope;
}

LinearWindow linear_window(const Curve& c, const ModulusWindow& within, double tolerance, std::size_t min_points) {
  const CurveBranch& b = c.load;
  std::size_t first = 0;
  while (first < b.size() && b.strain[first] < within.from) ++first;
  std::size_t last = first;
  while (last + 1 < b.size() && b.strain[last + 1] <= within.to) ++last;
  if (first >= b.size() || last - first + 1 < 3)
    throw std::invalid_argument(fmt::format("modulus: only {} loading points between strains {} and {} (need 3)",
                                            first < b.size() ? last - first + 1 : 0, within.from, within.to));
  LinearWindow out;
  std::size_t end = std::min(last, first + std::max<std::size_t>(min_points, 3) - 1);
  const Line line = fit_line(b, first, end);
  for (std::size_t e = end + 1; e <= last; ++e) {
    if (b.stress[e] < (1.0 - tolerance) * line.at(b.strain[e])) {
      out.linear = false;
      break;
    }
    end = e;
  }
  out.window = {within.from, b.strain[end]};
  out.points = end - first + 1;
  return out;
}

}  // namespace aerobpm
