#pragma once
// The calibration cost, the paper's Eq. 3: the L1 area between measured and simulated stress, for the loading and
// the unloading branch, from 0 to the largest measured strain:
//   F = int_0^eps_max |s_exp^load - s_sim^load| de + int_0^eps_max |s_exp^unload - s_sim^unload| de
// Both branches are resampled (linear interpolation) on a common uniform grid; an unloading branch is 0 below its
// residual strain (its smallest strain); a branch is held at its end value beyond its largest strain. The
// integral is the trapezoidal rule on that grid. Units: stress x strain (Pa).
#include <cstddef>

#include "experiments/curve.hpp"

namespace aerobpm {

struct CostTerms {
  double load = 0.0, unload = 0.0;
  double total() const { return load + unload; }
};

// A branch as a function of strain on [0, infinity) with the rules above.
double branch_value(const CurveBranch& b, double strain, bool unloading);

CostTerms curve_distance(const Curve& measured, const Curve& simulated, std::size_t grid_points = 2001);

// The area under the measured curve (both branches), the scale for a relative cost.
double curve_area(const Curve& c, std::size_t grid_points = 2001);

}  // namespace aerobpm
