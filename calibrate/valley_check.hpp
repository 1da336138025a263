#pragma once
// The local quadratic (uncertainty.hpp) fitted over +-10 % reads a valley where a parameter that moves the cost
// alone trades off against another. The cost of a DEM curve is not quadratic there (a kink where a branch of
// bonds starts to yield, a one-sided rise): the valley may not exist. This checks it by runs: the profile at
// +-t of the parameter, the other parameters minimised (NLopt's Nelder-Mead from the quadratic's valley point).
#include <cstddef>
#include <functional>
#include <vector>

#include "calibrate/uncertainty.hpp"

namespace aerobpm {

using CostFunction = std::function<double(const std::vector<double>&)>;

struct ValleySide {
  double move = 0.0;              // relative move of the parameter (+-t)
  double cost = 0.0;              // the lowest cost found with the others minimised
  std::vector<double> point;      // where
  int runs = 0;
  bool within = false;            // the cost came within the threshold of the best: the valley is there
};

struct ValleyCheck {
  std::vector<ValleySide> sides;  // the two sides; empty when a side lies outside the bounds
  // Both sides rise above the threshold: the profile leaves it within +-t, whatever the quadratic says.
  bool rises() const { return sides.size() == 2 && !sides[0].within && !sides[1].within; }
};

struct ValleyRequest {
  const std::vector<double>& x;                   // the optimum (absolute values)
  std::size_t k = 0;                              // the parameter checked
  const std::vector<ParameterInterval>& intervals;  // of the optimum: the valley's path and the initial steps
  const std::vector<double>& lower;               // the box
  const std::vector<double>& upper;
  double best = 0.0;                              // the optimum's cost
  double threshold = 0.0;                         // the intervals' threshold
  double move = 0.05;                             // t: the determined half-width
  double design_step = 0.1;                       // the largest initial step of the minimisation (relative)
  int runs_per_side = 12;
};

// Runs at most runs_per_side costs on each side; a side stops as soon as one comes within the threshold.
ValleyCheck check_valley(const ValleyRequest& request, const CostFunction& cost);

}  // namespace aerobpm
