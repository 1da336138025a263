#pragma once
// Young's modulus of a curve: the least-squares slope (with intercept) of the loading branch between two strains.
// The paper takes 1 % to 4 %; a material that yields inside that window gives a slope below its elastic modulus,
// so step 1 of a calibration takes the part of the window where the measured curve is still linear
// (linear_window) and checks the fitted law against it afterwards (calibration.hpp).
#include <cstddef>

#include "experiments/curve.hpp"

namespace aerobpm {

struct ModulusWindow {
  double from = 0.01, to = 0.04;
};

// Throws std::invalid_argument if fewer than 3 loading points fall in the window.
double youngs_modulus(const Curve& c, const ModulusWindow& w = {});

// The linear part of `within`: it starts at within.from; a line is fitted (least squares) to its first
// `min_points` loading points, and the window grows point by point up to within.to while the curve stays above
// that line less `tolerance` (relative to the line's stress). Yield and softening only lower a curve, so the
// test is one-sided, and a single point has to fall clearly below the line: ringing of a few per cent in the
// increments of a dynamic curve does not end the window, the onset of yield does. `linear` says whether the
// whole of `within` passed.
struct LinearWindow {
  ModulusWindow window;
  std::size_t points = 0;
  bool linear = true;
};
LinearWindow linear_window(const Curve& c, const ModulusWindow& within, double tolerance, std::size_t min_points = 5);

}  // namespace aerobpm
