#pragma once
// The two-step calibration of docs/model.md section 6.
//   Step 1: scale the bond and particle moduli until the simulated Young's modulus (least-squares slope of the
//           loading branch over the part of 1 % to 4 % where the measured curve is linear) matches the measured
//           one within a tolerance, by short elastic runs (a linear elastic bond law, no particle contacts: E_sim
//           is then proportional to E_b). By default this E_b is only the reference: step 2 gives every law it
//           evaluates its own E_b, from that law's modulus in the same window (modulus_per_law).
//   Step 2: the search over the bond law parameters (eps_y, beta, alpha) within bounds, minimising the Eq. 3 cost
//           of the full load/unload curve averaged over K specimens with fixed seeds (with joint curves, plus
//           each one's scaled distance: joint_curves.hpp); by default in stages (the
//           loading parameters against the loading branch with alpha held, then alpha, then all). Each stage: a
//           global design (a Latin hypercube over the box), then a search from the configured start and from the
//           best design points by the configured method (optimizer.hpp: Nelder-Mead with restarts as in the
//           paper, or a method of pagmo2 or NLopt); the lowest optimum is the result. Then an interval and a
//           verdict per parameter against the cost's noise and the replicate level (assessment.hpp), and the
//           posterior of the parameters given the measured curve's spread (posterior_stage.hpp).
// Every evaluation is logged as it finishes (evaluation_log.hpp); a restarted calibration replays the log.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/cost.hpp"
#include "calibrate/evaluation_log.hpp"
#include "calibrate/joint_curves.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/modulus.hpp"
#include "calibrate/optimizer.hpp"
#include "calibrate/posterior.hpp"
#include "calibrate/uncertainty.hpp"
#include "experiments/compression.hpp"

namespace aerobpm {

struct CalibrationSpec {
  bool fit_modulus = true;
  // The modulus is the slope over the part of `window` where the measured curve is linear (modulus.hpp: no
  // point more than linearity_tolerance below the line through the window's first points); 0: all of `window`.
  ModulusWindow window;
  double linearity_tolerance = 0.01;
  double modulus_tolerance = 0.005;  // relative
  int max_modulus_runs = 3;
  // After step 2, the fitted law's own modulus in that window is checked against the measured one; while they
  // differ by more than modulus_tolerance, E_b is rescaled and step 2 runs again from the fitted point, at most
  // this many times (0: no check).
  int max_consistency_rounds = 2;
  // Step 2 ties E_b to each law it evaluates: the law is loaded through the window as the full runs load it, and
  // E_b is scaled so that its own modulus matches the measured one (objective.hpp). Step 1's E_b is then only
  // the reference, and the check above is not needed. false: every law has step 1's E_b (the paper's procedure).
  // Only with fit_modulus: a given E_b stays given.
  bool modulus_per_law = true;
  // Step 2 in stages: the law parameters that act in the loading (aerogel: eps_y, beta) fitted to the loading
  // branch alone with those that act only in unloading (alpha: collapsed bonds pulled back) held at the start,
  // then the latter alone to the whole curve, then all from there (each stage with the global phase and the
  // starts). The whole curve alone lets the unloading parameter trade against the others along false valleys.
  bool loading_first = true;
  // The elastic runs go this much slower than the punch speed of the full runs: the initial slope needs more
  // quasi-static loading than the whole curve does (docs/calibration.md), and these runs are short anyway.
  double modulus_speed_ratio = 0.25;
  std::vector<std::size_t> fit;      // field indices of the bond law parameters to fit (default: all)
  std::vector<double> lower, upper;  // bounds of the fitted parameters (SI)
  // The global phase: before the simplex, global_points evaluations on a maximin Latin hypercube over the box of
  // the bounds (global_design.hpp, seed global_seed); then a simplex from the user's start and from each of the
  // (starts - 1) best points of the design, and the best of their optima is the result. The starts agree when each optimum
  // lies within the best one's intervals (or, without the assessment, within 5 % of it). 0 points and 1 start:
  // the simplex from the user's start only, as in the paper.
  int global_points = 12;
  // The search of step 2 from each start (optimizer.hpp): Nelder-Mead with its restarts, or a method of pagmo2 or
  // NLopt on the unit cube of the box; population methods evaluate `population` points a generation, CMA-ES and
  // xNES with a first spread of sigma0 (a fraction of the cube's side).
  SearchMethod method = SearchMethod::nelder_mead;
  int population = 8;  // two cores: a generation is four rounds of two runs
  double sigma0 = 0.3;
  int starts = 2;
  std::uint64_t global_seed = 1;
  double initial_step = 0.05;        // the simplex: each coordinate x (1 + initial_step)
  double xtol_rel = 1e-4, ftol_rel = 1e-4;
  int max_evaluations = 0;           // 0: 200 per fitted parameter (fminsearch's default); per start, restarts included
  // Nelder-Mead can collapse its simplex in a curved valley before reaching the minimum. After it stops, it is
  // restarted from the best point with a fresh simplex, up to `restarts` times, while a restart still improves
  // the cost by more than ftol_rel. A restart's simplex is larger (restart_step), so that it spans the flat
  // stretches where the first simplex shrank.
  int restarts = 2;
  double restart_step = 0.2;
  // Noise-aware stopping: before the simplex, the cost's noise is measured at the start from this many
  // perturbations of relative size 1e-9, and the simplex stops once the costs of its vertices differ by less than
  // the noise threshold (NLopt's ftol_abs, which Nelder-Mead tests on its best and worst vertex). 0: no noise
  // measurement, the simplex stops by ftol_rel, xtol_rel or the budget only. Not counted in max_evaluations.
  int noise_samples = 3;
  // A compression that goes unstable is run again at half the time step safety, up to this many times
  // (CompressionSpec::unstable_retries). 0: the corners and centre of the shipped box run stable at the default
  // safety (tests/experiments/test_corner_matrix.cpp); kept for boxes beyond it.
  int unstable_retries = 0;
  // After the simplex: the cost's noise at the optimum, a local quadratic model and an interval and verdict per
  // parameter (uncertainty.hpp): 1 + 2n + n(n-1)/2 design points and max(noise_samples, replicate_samples)
  // realisations of the optimum.
  bool assess_uncertainty = true;
  // The realisations of the optimum set its noise and its replicate level, a Student-t bound whose factor
  // t_0.975(n - 1) sqrt(1 + 1/n) falls from 4.97 at 3 to 2.51 at 8: with three, a spread estimated from three
  // distances widened every interval by the level's own uncertainty. Each costs two runs.
  int replicate_samples = 8;
  // A parameter that moves the cost alone within the determined width but that the local quadratic reads in a
  // valley: its profile at +-that width checked by runs, at most this many on each side (valley_check.hpp).
  int valley_runs = 12;
  // After the intervals: the posterior (posterior_stage.hpp) from a Latin hypercube of this many runs over a region
  // around the optimum, in one or two passes (with the optimum, at least the (n + 1)(n + 2) / 2 terms of a
  // quadratic; 0: none), checked by fresh runs at posterior_checks of its samples.
  int posterior_runs = 20;
  int posterior_checks = 4;
  UncertaintySpec uncertainty;
  std::size_t cost_grid = 2001;
};

struct CoarseModel;     // space_mapping.hpp
struct CurveCorrection;

struct CalibrationProblem {
  MeasuredCurve measured;
  std::vector<Specimen> specimens;  // generated once, reused by every evaluation
  ModelSpec model;                  // the starting point: law parameters x0 and the first E_b
  CompressionSpec compression;
  std::vector<JointCurve> joint;    // fitted together with `measured` (joint_curves.hpp), their specimens made
  // With a coarse model, step 2 searches on it by output space mapping, and this problem's model only refines
  // (space_mapping.hpp).
  std::shared_ptr<const CoarseModel> coarse;
  // With a correction, each simulated curve is corrected before its cost (space mapping's coarse calibrations).
  std::shared_ptr<const CurveCorrection> correction;
};

// One step of output space mapping (space_mapping.hpp): the coarse calibration k and the fine curves at its optimum.
struct MappingStep {
  std::vector<double> x;  // the coarse optimum x_k
  double coarse_cost = 0.0, coarse_seconds = 0.0;  // against its (corrected) target
  int coarse_evaluations = 0;
  double moved = std::numeric_limits<double>::quiet_NaN();  // the largest relative move of a parameter from x_{k-1}
  double fine_cost = std::numeric_limits<double>::quiet_NaN();  // the fine model's at x_k (NaN: converged before it)
  int fine_runs = 0;  // x_k and its moved points (the correction's slopes)
  double fine_seconds = 0.0;
};

// One simplex of the global phase: where it started and where it ended.
struct StartResult {
  std::vector<double> from, fitted;
  double from_cost = 0.0, cost = 0.0;
  int evaluations = 0;
  std::string stop_reason;
  bool agrees = true;  // its optimum lies within the best one's intervals
  // It does not, but it is costlier than the best by more than twice the best's excess over the replicate level plus
  // the intervals' threshold (assessment.hpp, judge_starts): a false valley, which leaves the verdicts alone.
  bool dismissed = false;
};

struct CalibrationResult {
  ModelSpec model;  // fitted
  ModulusWindow configured_window;  // the spec's window and linearity tolerance ...
  double linearity_tolerance = 0.0;
  ModulusWindow modulus_window;    // ... and where the modulus was taken
  bool window_linear = true;       // the measured curve is linear over the whole configured window
  double measured_modulus = 0.0, simulated_modulus = 0.0;  // the curve's; step 1's elastic runs'
  double law_modulus = 0.0;        // the fitted law's (0: not checked)
  double elastic_bond_youngs = 0.0;  // E_b as step 1's elastic runs left it, before the check rescaled it
  int modulus_runs = 0, consistency_rounds = 0;
  int stage_evaluations = 0;  // loading_first: the searches before the last one (in `evaluations` too)
  bool consistency_undone = false;  // the last round fitted the curve worse and was undone
  bool modulus_per_law = false;     // step 2 tied E_b to each law (elastic_bond_youngs its reference)
  std::vector<std::string> names;   // fitted parameter keys
  std::vector<double> start, fitted;
  CostTerms start_cost, best_cost;
  double measured_area = 0.0;       // area under the measured curve (scale of the cost)
  SearchMethod method = SearchMethod::nelder_mead;
  int evaluations = 0, replayed = 0;
  std::string stop_reason;
  int global_evaluations = 0;       // the space-filling design's
  std::vector<StartResult> starts;  // in the order they ran; the best one is the result
  bool starts_agree = true;
  std::optional<CostNoise> start_noise, optimum_noise;
  // With assess_uncertainty: the distances between the optimum's curve and its noise realisations (mean, sd), and
  // whether the best cost lies within their level (mean + 2 sd): the fit then reproduces the measured curve as
  // well as the model reproduces itself.
  std::optional<CostNoise> replicate;
  bool within_replicate = false;
  std::vector<ParameterInterval> intervals;  // with assess_uncertainty ...
  double design_step = 0.0;                  // ... from a design of +-this (relative) around the optimum
  // The cost rise that bounds the intervals: the largest of the noise threshold at the optimum, ftol_rel x its
  // cost (the simplex stops once its vertices agree within it, so where along a flat valley it stops is known no
  // better), and the replicate level less the best cost (a rise the truth's own realisations can show).
  double interval_threshold = 0.0;
  std::string interval_threshold_source;  // which of the three, in words (the report's explanation)
  std::optional<PosteriorResult> posterior;  // with assess_uncertainty and posterior_runs
  std::vector<MappingStep> mapping;  // with a coarse model (CalibrationProblem::coarse), in order
  bool mapping_converged = false;    // the last step moved less than its tolerance
  Curve fitted_curve;               // mean simulated curve at the optimum
  std::vector<CompressionRun> fitted_runs;
  std::vector<Curve> fitted_joint;  // each joint curve's at the optimum (CalibrationProblem::joint)
  double wall_seconds = 0.0;
};

// Every simulation spreads its independent runs over the ranks (the specimens of an evaluation; the points of a
// batch known before their costs: the noise points, the global design, the first simplex of each start and
// restart, the assessment's design), and every rank follows the same optimisation. The result is bitwise the
// same for any number of ranks; the log (the root writes it) too, but for its wall times.
CalibrationResult calibrate(const CalibrationProblem& problem, const CalibrationSpec& spec, EvaluationLog& log,
                            const Ranks& ranks = Ranks::single());

// NLopt's Nelder-Mead builds its first simplex from x with these initial steps: it evaluates x, then for each
// coordinate k the best point so far with coordinate k moved by step k (a vertex beyond a bound is put on the
// bound, or, when x is within a tenth of the step of it, moved the other way by the step, and halfway to the
// farther bound if that leaves the box too). first_simplex: those n + 1 points when no vertex improves on x (x,
// then x with coordinate k moved). simplex_candidates: every point it may ask for, whichever vertices improve: x
// with any set of coordinates moved, 2^n points. The calibration evaluates them ahead of the optimiser's requests.
std::vector<std::vector<double>> first_simplex(const std::vector<double>& x, const std::vector<double>& step,
                                               const std::vector<double>& lower, const std::vector<double>& upper);
std::vector<std::vector<double>> simplex_candidates(const std::vector<double>& x, const std::vector<double>& step,
                                                    const std::vector<double>& lower,
                                                    const std::vector<double>& upper);

// The names of the fitted parameters of a spec for a law (outputs).
std::vector<std::string> fitted_names(const BondLaw& law, const CalibrationSpec& spec);
// The parameter columns of the evaluation log: E_b, then every parameter of the law (fitted or held).
std::vector<std::string> log_columns(const BondLaw& law);

}  // namespace aerobpm
