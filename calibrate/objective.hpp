#pragma once
// The cost of the fitted parameters as step 2 and the assessment after it see it (calibration.hpp): the Eq. 3
// cost at a point (of the measured curve, plus the joint curves' scaled distances: joint_curves.hpp), from the
// log when it holds it, else simulated (or taken from a batch computed ahead) and logged; the best point of the
// search so far, and the search's budget of evaluations.
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/calibration.hpp"

namespace aerobpm {

// The scene in which a law's own modulus is measured when E_b is tied to it (CalibrationSpec::modulus_per_law):
// the full runs' loading, cut just past the window (two strain steps), without the unloading. It is the start of
// the full run itself, so at the parameters that made a synthetic curve it reproduces that curve's window.
CompressionSpec window_compression(const CompressionSpec& full, const ModulusWindow& window);

// A log row's key: E_b and every law parameter, the fitted ones and those held at the model's value, in the
// law's order (the columns of log_columns()).
std::vector<double> log_key(const ModelSpec& model);

// The field indices of the fitted parameters: the spec's, or every parameter of the law.
std::vector<std::size_t> fit_indices(const BondLaw& law, const CalibrationSpec& spec);

// A point's mean simulated curves: the measured curve's, then one per joint curve (CalibrationProblem::joint).
using PointCurves = std::vector<Curve>;

class Objective {
 public:
  // The Eq. 3 cost at x (the fitted parameters), from the log when any curve stage holds it (the simplex, the
  // noise and the design points all evaluate the same cost), else simulated and logged under `stage`.
  struct Cost {
    CostTerms terms;
    bool ran = false;
    std::string logged_as;  // the stage of the log row it came from
    EnsembleRun run;
    std::vector<Curve> joint;  // the joint curves' (when ran)
  };

  // The best point of one start, kept while the others run.
  struct Best {
    double cost;
    std::vector<double> x;
    CostTerms terms;
    Curve curve;
    std::vector<CompressionRun> runs;
    std::vector<Curve> joint;
    bool in_memory;
  };

  // The cost of the law parameters spec.fit (all of them when empty) of `model`, which holds E_b and the other
  // parameters. The arguments passed by reference must outlive it; its budget is 0 until set_max_evaluations().
  Objective(const CalibrationProblem& problem, const CalibrationSpec& spec, EvaluationLog& log, const Ranks& ranks,
            const ModelSpec& model);

  // An evaluation of the search (logged as "simplex", counted against the budget); it may become the best point.
  double operator()(const std::vector<double>& x);
  // A cost outside the simplex (noise, design points): logged, never a candidate for the optimum, so that the
  // fitted point is the simplex's whatever the assessment around it finds.
  double extra_cost(const std::vector<double>& x, const std::string& stage, int index, int of);
  Cost cost_at(const std::vector<double>& x, const std::string& stage, int index);
  // The mean curves at xs (the measured curve's and each joint curve's), simulated as one batch spread over the
  // ranks whether or not the log holds their costs
  // (it keeps no curves: a resumed calibration runs them again, to the same bits); each point the log does not
  // hold yet is logged under `stage`, numbered from first_index.
  std::vector<PointCurves> curves_at(const std::vector<std::vector<double>>& xs, const std::string& stage,
                                    int first_index);
  // The cost's noise at x: its cost and `count` perturbations of relative size 1e-9 (uncertainty.hpp).
  CostNoise measure_noise(const std::vector<double>& x, double cost_at_x, int count);

  // The replicate level at the best point: the Eq. 3 distances between its own curve and each of `count`
  // realisations of it (its noise points), logged as kReplicateStage. Two runs of the same model differ by that
  // much, so a fit whose cost is within it reproduces the measured curve as well as the model reproduces itself.
  CostNoise replicate_distances(int count);

  // Evaluates at once, spread over the ranks as (point, specimen) items, the points of xs that neither the log
  // nor an earlier batch holds. The simplex and the assessment ask for them later, one at a time; cost_at()
  // answers from here and logs them then, so the log's rows and their order are those of one process computing
  // them on request. A point never asked for costs time only: nothing depends on these guesses being right.
  void prefetch(const std::vector<std::vector<double>>& xs);
  // What to evaluate ahead of a simplex from x: every point it may ask for first (simplex_candidates) when that
  // batch takes no more rounds of the ranks than its n + 1 requests one after the other would; otherwise the two
  // it asks for whatever the costs (x and its first vertex).
  std::vector<std::vector<double>> simplex_guesses(const std::vector<double>& x,
                                                   const std::vector<double>& step) const;

  // E_b tied to each law (CalibrationSpec::modulus_per_law): the law x is loaded through the window at the
  // reference E_b (model().bond_youngs: the start law's own, found from step 1's), and its E_b is that one times
  // measured / simulated modulus (the modulus is nearly proportional to E_b for a law of strains; a correction
  // above 0.1 % is refined by a secant step through a second run), so that its own modulus matches the measured
  // one. Without it every law has the reference E_b.
  void tie_modulus(double measured_modulus, const ModulusWindow& window);
  bool tied() const { return tie_.has_value(); }
  double youngs_at(const std::vector<double>& x);  // the window run from the log, computed ahead, or simulated
  // The model of law x: at its tied E_b (computed if need be), or at the reference E_b.
  ModelSpec model_at(const std::vector<double>& x);
  // The search sees the loading branch's part of the cost alone (the first stage of loading_first,
  // calibration.hpp), or the whole cost. Every row is logged whole either way.
  void set_loading_only(bool on) { loading_only_ = on; }
  ModelSpec law_at(const std::vector<double>& x) const;  // at the reference E_b
  std::string params_text(const std::vector<double>& x) const;  // " name=value" for each fitted parameter

  Best take_best();
  void restore_best(Best b);
  // After E_b changed, or before another start: the best point so far belongs to another cost or another start.
  void forget_best();

  int evaluations() const { return evaluations_; }  // the search's, replayed ones included
  int replayed() const { return replayed_; }        // the search's evaluations taken from its own log rows
  int max_evaluations() const { return max_evaluations_; }
  void set_max_evaluations(int n) { max_evaluations_ = n; }  // the count of evaluations() at which a search stops
  double best_cost() const { return best_; }
  const std::vector<double>& best_x() const { return best_x_; }
  const CostTerms& best_terms() const { return best_terms_; }
  const CostTerms& first_terms() const { return first_terms_; }  // the search's first evaluation's
  const std::vector<std::size_t>& fit() const { return fit_; }
  const std::vector<std::string>& names() const { return names_; }
  const ModelSpec& model() const { return model_; }
  // Step 1's check rescales E_b between rounds of step 2.
  void set_bond_youngs(double e) { model_.bond_youngs = e; }
  const CompressionSpec& compression() const { return compression_; }
  const EvaluationLog& log() const { return *log_; }

 private:
  bool logged(const std::vector<double>& key) const;
  // The modulus of m in the window: from the log, computed ahead, or (may_run) simulated; logged when it is not
  // from the log. Without may_run nothing runs or is logged, and nullopt says it is not known yet.
  std::optional<double> window_modulus(const ModelSpec& m, bool may_run);
  // The tied E_b of law x (kTieRuns window runs at most); without may_run, nullopt unless all are known, and the
  // model of the first one missing into *missing.
  static constexpr int kTieRuns = 2;
  std::optional<double> tied_youngs(const std::vector<double>& x, bool may_run, ModelSpec* missing = nullptr);
  std::vector<double> fitted_values(const ModelSpec& m) const;
  // The joint curves of each model (one batch over the ranks per joint curve): per model, one curve per joint curve.
  std::vector<std::vector<Curve>> joint_curves(const std::vector<ModelSpec>& models) const;
  // The Eq. 3 cost of the curves of model m: the measured curve's distance (from the problem's correction of the
  // curve, when it has one) plus the joint curves' (joint_distance).
  CostTerms cost_of(const Curve& curve, const std::vector<Curve>& joint, const ModelSpec& m) const;
  void prefetch_windows(const std::vector<std::vector<double>>& xs);

  struct Tie {
    double measured = 0.0;
    ModulusWindow window;
    CompressionSpec compression;  // window_compression() of the full runs'
  };
  std::optional<Tie> tie_;
  struct WindowAhead {
    double modulus = 0.0, seconds = 0.0;
  };
  std::map<std::vector<double>, WindowAhead> windows_ahead_;  // by log key at the reference E_b
  bool loading_only_ = false;

  // Costs computed ahead of their request (prefetch()), by log key; cost_at() takes them from here.
  struct Ahead {
    CostTerms terms;
    EnsembleRun run;
    std::vector<Curve> joint;
    double seconds = 0.0;  // the batch's wall time per evaluation
  };

  const CalibrationProblem* problem_;
  CompressionSpec compression_;  // the problem's, with the spec's unstable_retries
  const CalibrationSpec* spec_;
  EvaluationLog* log_;
  const Ranks* ranks_;
  ModelSpec model_;
  std::vector<std::size_t> fit_;
  std::vector<std::string> names_;
  int evaluations_ = 0, replayed_ = 0, max_evaluations_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
  CostTerms best_terms_, first_terms_;
  Curve best_curve_;
  std::vector<CompressionRun> best_runs_;
  std::vector<Curve> best_joint_;
  bool best_in_memory_ = false;
  double simulated_seconds_ = 0.0;
  int simulated_ = 0;
  int noise_index_ = 0;  // noise evaluations so far (their log index)
  std::map<std::vector<double>, Ahead> ahead_;
};

}  // namespace aerobpm
