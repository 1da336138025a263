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

// Whether each start's optimum lies within the intervals of the best (within 5 % of it, parameter by parameter,
// where no interval was assessed). A start that ended as low as the best (its cost within the intervals'
// threshold of it) but outside the best's interval of a parameter makes that parameter not determined, whatever
// its interval says: the curve then fits as well at two places along it. A start that ended clearly higher (by
// more than the threshold) found another valley, not another answer: it is reported, and it leaves the verdicts
// as they are.
void judge_starts(const std::vector<double>& best, CalibrationResult& out);

}  // namespace aerobpm
