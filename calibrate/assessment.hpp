#pragma once
// After the search of step 2 (calibration.hpp): an interval and a verdict for each fitted parameter from a local
// model of the cost around the optimum (uncertainty.hpp), and whether the starts of step 2 agree.
#include <vector>

#include "calibrate/calibration.hpp"
#include "calibrate/objective.hpp"

namespace aerobpm {

// The local model around the optimum: the design points, the noise points and the logged simplex evaluations
// near it (reused), then an interval and a verdict per parameter (out.intervals, out.optimum_noise,
// out.interval_threshold, out.design_step).
void assess_uncertainty(Objective& obj, const CalibrationSpec& spec, CalibrationResult& out);

// The points of a local sample (relative coordinates u, costs) that show the fitted point is on a slope: cost below
// best - threshold and a move of half the design step h or more in some parameter. Closer points are other
// realisations of the optimum, not a direction (the cost of one varies by more than its 1e-9 noise).
std::vector<std::size_t> slope_points(const std::vector<std::vector<double>>& u, const std::vector<double>& costs,
                                      double best, double threshold, double h);
// Whether point u moves parameter k by half the design step or more.
bool moves_on_design_scale(const std::vector<double>& u, std::size_t k, double h);

// The replicate level: the mean distance between the optimum's curve and its realisations' plus the 95 %
// prediction bound of one more (Student's t over the n distances, t_0.975(n - 1) sqrt(1 + 1/n): 4.97 spreads for
// three, 2.0 in the limit). The spread is the larger of theirs and that of the realisations' costs (distances
// between realisations as well, against the measured curve): three samples can put one far too low (measured:
// 1.3e-6 MPa against 1.0e-5 MPa at the same point).
double replicate_level(const CostNoise& replicate, const CostNoise& optimum_noise);

// Whether each start's optimum lies within the intervals of the best (within 5 % of it, parameter by parameter,
// where no interval was assessed). A parameter on which a start ends outside the best's interval is not
// determined whatever that interval says: the best may itself lie in a false valley, its interval then
// describing that valley only. Unless that start is costlier than the best by more than twice the best's excess
// over the replicate level plus the intervals' threshold: it then found a false valley (dismissed); the excess
// bounds how far either search stopped short of its valley's floor. On the recovery sweeps the false bests had
// their other start within 1.1-1.9 times their cost, the true ones above the level at 12-122 times; a rule that
// dismissed every clearly costlier start made 6 of 14 "determined" verdicts miss (docs/calibration.md).
void judge_starts(const std::vector<double>& best, double best_cost, CalibrationResult& out);

}  // namespace aerobpm
