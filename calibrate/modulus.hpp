#pragma once
// Young's modulus of a curve: the least-squares slope (with intercept) of the loading branch between two strains,
// 1 % and 4 % by default as in the paper.
#include "experiments/curve.hpp"

namespace aerobpm {

struct ModulusWindow {
  double from = 0.01, to = 0.04;
};

// Throws std::invalid_argument if fewer than 3 loading points fall in the window.
double youngs_modulus(const Curve& c, const ModulusWindow& w = {});

}  // namespace aerobpm
