#pragma once
// Output space mapping (docs/fidelity.md, "A calibration at the material's fidelity"): the search of step 2 runs on
// a coarse model (fewer, smaller specimens at a faster punch), corrected by the fine model's curve, and the fine
// model (the calibration's own specimens and punch speed) only refines at the end.
//   x_0: the coarse model calibrated against the measured curve M, from the configured start, by the configured
//        search (the global phase and the starts).
//   k = 0, 1, ...: the fine curve F(x_k) and the coarse curve C(x_k) give the discrepancy d_k = F(x_k) - C(x_k) on
//        the measured curve's strains; the coarse model calibrated against M - d_k from x_k (one local search)
//        gives x_{k+1}; until every fitted parameter moves by less than xtol_rel, or max_iterations.
// At a fixed point the corrected coarse curve is the fine one, but the coarse model's slopes, not the fine one's,
// set where its optimum lies; so the fine calibration then refines from the best fine point by a short local
// search, and its assessment (intervals, verdicts, posterior) is the fine model's own.
#include <memory>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"

namespace aerobpm {

struct MappingSpec {
  double punch_speed = 2.0;         // m/s, the coarse model's
  int max_iterations = 6;           // coarse calibrations, each but the last followed by a fine evaluation
  double xtol_rel = 0.02;           // converged when no parameter moves by more (relative)
  int refine_evaluations = 20;      // the fine model's local search after the mapping: its budget ...
  double refine_step = 0.02;        // ... and its first simplex (each coordinate x (1 + refine_step))
};

struct CoarseModel {
  MappingSpec spec;
  std::vector<Specimen> specimens;
  CompressionSpec compression;      // the fine model's, at spec.punch_speed
  std::string log_folder;           // one evaluation log per coarse calibration: coarse_<k>.csv
  std::string fingerprint;          // of the fine calibration; each coarse log adds its target's
  std::vector<std::string> columns;  // the logs' parameter columns (log_columns)
};

// The fine calibration's spec after the mapping: the configured assessment, a local search from one start.
CalibrationSpec refinement_spec(const CalibrationSpec& spec, const CoarseModel& coarse);

// The mapping from the user's start x0 (the fine problem's start law); fine.coarse must be set. `fine` evaluates
// the fine model (its evaluations are logged as kMappingStage, so that the refinement's search finds them); each
// step lands in out.mapping. Returns the mapped point with the lowest fine cost.
class Objective;
std::vector<double> space_mapped_start(const CalibrationProblem& fine_problem, const CalibrationSpec& spec,
                                       Objective& fine, const std::vector<double>& x0, const ModulusWindow& window,
                                       const Ranks& ranks, CalibrationResult& out);

// M - (F - C), branch by branch, on the cost's grid of `grid_points` from 0 to M's largest strain (the nodes of
// its trapezoidal rule, so that the cost of the coarse curve against it is the corrected one exactly there;
// below M's residual strain its unloading branch is -(F - C), where M is 0): the target of a coarse calibration
// corrected by the discrepancy of the fine curve F and the coarse curve C.
MeasuredCurve corrected_target(const MeasuredCurve& measured, const Curve& fine, const Curve& coarse,
                               std::size_t grid_points);

}  // namespace aerobpm
