#pragma once
// Output space mapping with a first-order correction (docs/fidelity.md, "A calibration at the material's
// fidelity"): the search of step 2 runs on a coarse model (fewer, smaller specimens at a faster punch) whose curve
// is corrected towards the fine model's (the calibration's own specimens and punch speed); the fine model only
// corrects, refines at the end and is assessed.
//   x_0: the coarse model calibrated against the measured curve M, from the configured start, by the configured
//        search (the global phase and the starts).
//   k = 0, 1, ...: the fine curve F and the coarse curve C at x_k and at x_k moved by jacobian_step in each fitted
//        parameter (one batch of n + 1 fine runs) give the correction
//          F(x) ~ C(x) + d_k + sum_i s_i (x_i - x_k,i),   d_k = F(x_k) - C(x_k),  s_i = dF/dx_i - dC/dx_i,
//        on the cost's grid; the coarse model calibrated against M through it from x_k (one local search) gives
//        x_{k+1}; until no fitted parameter moves by more than xtol_rel, or max_iterations.
// With the slopes, the corrected coarse model has the fine model's value and slopes at x_k, so a point where the
// mapping stops moving is where the fine cost stops falling to first order (without them, the coarse model's slopes
// would set where its optimum lies). The fine model then refines from the mapped point with the lowest fine cost
// by a short local search, and its assessment (intervals, verdicts, posterior) is its own.
#include <memory>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"

namespace aerobpm {

// The folder in a calibration's output that holds the coarse model's logs (`--restart` removes it with log.csv).
inline constexpr const char* kSpaceMappingFolder = "space_mapping";

struct MappingSpec {
  double punch_speed = 2.0;         // m/s, the coarse model's
  int max_iterations = 6;           // coarse calibrations; each but the last followed by n + 1 fine runs
  double xtol_rel = 0.02;           // converged when no parameter moves by more (relative)
  double jacobian_step = 0.05;      // the slopes' finite differences: each parameter x (1 + this)
  int refine_evaluations = 20;      // the fine model's local search after the mapping: its budget ...
  double refine_step = 0.02;        // ... and its first simplex (each coordinate x (1 + refine_step))
};

struct CoarseModel {
  MappingSpec spec;
  std::vector<Specimen> specimens;
  CompressionSpec compression;      // the fine model's, at spec.punch_speed
  // One evaluation log per coarse calibration, coarse_<k>.csv, and per correction's coarse points,
  // coarse_points_<k>.csv; each holds the fine calibration's fingerprint and, from k = 1, its correction's, so a log
  // of an earlier correction is derived data of another run and is replaced.
  std::string log_folder;
  std::string fingerprint;          // of the fine calibration; each coarse log adds its target's
  std::vector<std::string> columns;  // the logs' parameter columns (log_columns)
};

// The fine calibration's spec after the mapping: the configured assessment, a local search from one start
// (Nelder-Mead: a population method's first generation would spread over the box).
CalibrationSpec refinement_spec(const CalibrationSpec& spec, const CoarseModel& coarse);

// The mapping from the user's start x0 (the fine problem's start law); fine_problem.coarse must be set. `fine`
// evaluates the fine model (its runs are logged as kMappingStage, so that the refinement's search finds x_k); the
// coarse model is tied to measured_modulus in `window` as the fine one is. Each step lands in out.mapping. Returns
// the mapped point with the lowest fine cost.
class Objective;
std::vector<double> space_mapped_start(const CalibrationProblem& fine_problem, const CalibrationSpec& spec,
                                       Objective& fine, const std::vector<double>& x0, const ModulusWindow& window,
                                       double measured_modulus, const Ranks& ranks, CalibrationResult& out);

// A first-order correction of curves on the cost's grid (`points` nodes from 0 to `end`): a curve C at x becomes
// C + offset + sum_i slopes[i] (x_i - x0_i), node by node, both branches.
struct CurveCorrection {
  std::vector<double> x0;
  std::size_t points = 2001;
  double end = 0.0;
  bool unloading = true;                    // the measured curve has an unloading branch
  std::vector<double> offset;               // loading nodes, then unloading nodes (ascending strain)
  std::vector<std::vector<double>> slopes;  // per fitted parameter, per unit of it
  Curve apply(const Curve& c, const std::vector<double>& x) const;
};

// The correction around x0 from the fine and coarse curves at x0 and at x0 moved in coordinate i by steps[i].
CurveCorrection first_order_correction(const std::vector<double>& x0, const std::vector<double>& steps,
                                       const Curve& fine, const Curve& coarse, const std::vector<Curve>& fine_moved,
                                       const std::vector<Curve>& coarse_moved, double end, std::size_t points,
                                       bool unloading = true);

}  // namespace aerobpm
