#include "calibrate/modulus.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace aerobpm {

double youngs_modulus(const Curve& c, const ModulusWindow& w) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  const CurveBranch& b = c.load;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double x = b.strain[k], y = b.stress[k];
    if (x < w.from || x > w.to) continue;
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  if (n < 3)
    throw std::invalid_argument(
        fmt::format("modulus: only {} loading points between strains {} and {} (need 3)", n, w.from, w.to));
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace aerobpm
