#pragma once
// The posterior stage of a calibration (after the intervals, assessment.hpp): a Latin hypercube of runs over a
// region around the optimum (posterior_region: three times each parameter's profile half-width, 5-50 %), the
// curve surrogate fitted to their curves and the optimum's, the posterior on its grid (posterior.hpp). Where that
// posterior fills less than a third of the region along some parameter, a second pass: as many runs over +-5 sd
// around its mean, the surrogate refitted to the runs inside (a quadratic over mostly empty space would carry its
// lack of fit there into the posterior). Then fresh runs at some of its samples check the surrogate where the
// posterior puts its mass. With joint curves the surrogate covers every curve's points and each curve has its own
// error model (posterior.hpp).
#include "calibrate/calibration.hpp"
#include "calibrate/objective.hpp"

namespace aerobpm {

PosteriorResult assess_posterior(Objective& obj, const CalibrationSpec& spec, const CalibrationProblem& problem,
                                 const CalibrationResult& out);

}  // namespace aerobpm
