#include "calibrate/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "calibrate/assessment.hpp"
#include "experiments/outputs.hpp"
#include "experiments/subprocess.hpp"
#include "experiments/warnings.hpp"

namespace aerobpm {

namespace {
constexpr std::size_t kReportGrid = 2001;  // the cost's default grid

std::string params_text(const std::vector<std::string>& names, const std::vector<double>& v) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += fmt::format("{}{} = {:.6g}", k ? ", " : "", names[k], v[k]);
  return s;
}

// Each parameter's verdict, for the figure's title.
std::string verdicts_text(const std::vector<ParameterInterval>& intervals) {
  std::string s;
  for (const ParameterInterval& iv : intervals) s += fmt::format("{}{}: {}", s.empty() ? "\n" : "; ", iv.name, to_string(iv.verdict));
  return s;
}

// The noise and the intervals as tables of their own in fitted.toml (a model reader reads [model] only).
std::string uncertainty_toml(const CalibrationResult& r) {
  std::string s;
  const auto noise = [&](const char* name, const std::optional<CostNoise>& n) {
    if (n) s += fmt::format("\n[fit.{}]\ncost_MPa = {:.10g}\nsd_MPa = {:.6g}\nrealisations = {}\n", name, n->cost * 1e-6,
                            n->sd * 1e-6, n->samples.size());
  };
  noise("noise_at_start", r.start_noise);
  noise("noise_at_optimum", r.optimum_noise);
  if (r.replicate)
    s += fmt::format("\n[fit.replicate]\ndistance_MPa = {:.10g}\nsd_MPa = {:.6g}\nlevel_MPa = {:.6g}\nrealisations = {}\n"
                     "within = {}\n",
                     r.replicate->cost * 1e-6, r.replicate->sd * 1e-6,
                     replicate_level(*r.replicate, *r.optimum_noise) * 1e-6, r.replicate->samples.size(),
                     r.within_replicate);
  if (!r.intervals.empty()) s += fmt::format("\n[fit.interval]\nthreshold_MPa = {:.6g}\n", r.interval_threshold * 1e-6);
  for (const ParameterInterval& iv : r.intervals) {
    s += fmt::format("\n[fit.interval.{}]\nverdict = \"{}\"\n", iv.name, to_string(iv.verdict));
    if (iv.lower) s += fmt::format("lower = {:.6g}\n", *iv.lower);
    if (iv.upper) s += fmt::format("upper = {:.6g}\n", *iv.upper);
    s += fmt::format("reason = \"{}\"\n", iv.reason);
  }
  return s;
}

// The posterior's summary in fitted.toml: its error model, each parameter's moments and 90 % credible interval,
// the correlations in the order of the fitted parameters.
std::string posterior_toml(const CalibrationResult& r) {
  if (!r.posterior) return "";
  const Posterior& p = r.posterior->posterior;
  std::string s = fmt::format(
      "\n[fit.posterior]\nruns = {}\npasses = {}\nmodel_error_MPa = {:.6g}\ndata_points = {}\neffective_points = {:.4g}\n"
      "autocorrelation = {:.4g}\nsurrogate_rms_MPa = {:.6g}\nprediction_rms_MPa = {:.6g}\ngrid = {}\nbootstrap = {}\n"
      "correlation = [",
      r.posterior->runs, r.posterior->passes, p.model_error * 1e-6, p.data_points, p.effective_points, p.autocorrelation,
      p.surrogate_rms * 1e-6, p.prediction_rms * 1e-6, p.grid, p.bootstrap);
  for (std::size_t j = 0; j < p.correlation.size(); ++j) {
    s += j ? ", [" : "[";
    for (std::size_t k = 0; k < p.correlation[j].size(); ++k) s += fmt::format("{}{:.4f}", k ? ", " : "", p.correlation[j][k]);
    s += "]";
  }
  s += "]\n";
  for (std::size_t j = 0; j < p.parameters.size(); ++j) {
    const ParameterPosterior& q = p.parameters[j];
    s += fmt::format("\n[fit.posterior.{}]\nmean = {:.6g}\nmedian = {:.6g}\nsd = {:.6g}\nlower_90 = {:.6g}\n"
                     "upper_90 = {:.6g}\nregion = [{:.6g}, {:.6g}]\ncut_by_region = {}\n",
                     q.name, q.mean, q.median, q.sd, q.lower, q.upper, p.region.lower[j], p.region.upper[j],
                     q.reaches_edge);
  }
  return s;
}

// The posterior's samples for the corner plot, with the fit and the intervals in '#' lines.
std::string posterior_csv(const CalibrationResult& r) {
  const Posterior& p = r.posterior->posterior;
  std::string s = "# samples of the calibration's posterior (docs/calibration.md), drawn from its grid\n# fitted =";
  for (std::size_t j = 0; j < r.fitted.size(); ++j) s += fmt::format("{}{:.10g}", j ? "," : " ", r.fitted[j]);
  s += "\n";
  for (const ParameterPosterior& q : p.parameters)
    s += fmt::format("# interval_{} = {:.10g},{:.10g}\n", q.name, q.lower, q.upper);
  for (std::size_t j = 0; j < r.names.size(); ++j) s += (j ? "," : "") + r.names[j];
  s += "\n";
  for (const auto& x : p.samples) {
    for (std::size_t j = 0; j < x.size(); ++j) s += fmt::format("{}{:.10g}", j ? "," : "", x[j]);
    s += "\n";
  }
  return s;
}

std::string posterior_markdown(const CalibrationResult& r, bool plotted) {
  if (!r.posterior) return "";
  const PosteriorResult& pr = *r.posterior;
  const Posterior& p = pr.posterior;
  std::string md = fmt::format(
      "## Posterior\n\nThe measured points as the simulated curve plus Gaussian errors: each point's standard error "
      "(the curve's spread over its samples / sqrt(samples)) and a model error of **{:.3g} MPa** that the data set "
      "(its maximum-likelihood value at the optimum). The residuals' lag-1 autocorrelation {:.3f} makes the {} "
      "points count as {:.3g} independent ones. The simulated curve is a quadratic surrogate fitted to the runs over "
      "the region below ({} runs in {} pass(es); rms residual {:.3g} MPa); the prior is uniform over the region, the density integrated on a "
      "grid of {} nodes per parameter, averaged over {} residual-bootstrap refits of the surrogate (its own "
      "uncertainty from the runs' noise).\n\n| parameter | fitted | posterior mean | median | 90 % credible interval | "
      "region |\n|---|---|---|---|---|---|\n",
      p.model_error * 1e-6, p.autocorrelation, p.data_points, p.effective_points, pr.runs, pr.passes,
      p.surrogate_rms * 1e-6,
      p.grid, p.bootstrap);
  for (std::size_t j = 0; j < p.parameters.size(); ++j) {
    const ParameterPosterior& q = p.parameters[j];
    md += fmt::format("| {} | {:.6g} | {:.6g} | {:.6g} | [{:.6g}, {:.6g}]{} | [{:.6g}, {:.6g}] |\n", q.name,
                      r.fitted[j], q.mean, q.median, q.lower, q.upper,
                      q.reaches_edge ? " (cut by the region: wider)" : "", p.region.lower[j], p.region.upper[j]);
  }
  md += "\nCorrelations:\n\n|";
  for (const ParameterPosterior& q : p.parameters) md += " | " + q.name;
  md += " |\n|---";
  for (std::size_t j = 0; j < p.parameters.size(); ++j) md += "|---";
  md += "|\n";
  for (std::size_t j = 0; j < p.parameters.size(); ++j) {
    md += "| " + p.parameters[j].name;
    for (double c : p.correlation[j]) md += fmt::format(" | {:.3f}", c);
    md += " |\n";
  }
  if (!pr.checks.empty()) {
    md += fmt::format("\nThe surrogate checked by fresh runs at posterior samples: the rms difference of a run's stresses "
                      "from the surrogate's, against what the fit's residual says a fresh run should differ by "
                      "({:.3g} MPa: a run's own realisation noise and the fit's error).\n\n| sample | rms (MPa) |\n|---|---|\n",
                      p.prediction_rms * 1e-6);
    for (const PosteriorCheck& c : pr.checks) md += fmt::format("| {} | {:.3g} |\n", params_text(r.names, c.x), c.rms * 1e-6);
  }
  if (plotted) md += "\n![posterior: samples and marginals](posterior.png)\n";
  return md + "\n";
}

std::string history_csv(const EvaluationLog& log, const std::vector<std::string>& names) {
  std::string s = "# every evaluation of the calibration, in order (stages modulus and modulus_check: cost is "
                  "the simulated modulus in MPa; global: the space-filling design of the first phase; noise and "
                  "uncertainty: the points around the start and the optimum, not candidates)\n";
  s += "stage,evaluation,bond_youngs_modulus_MPa";
  for (const auto& n : names) s += "," + n;
  s += ",cost_MPa,cost_load_MPa,cost_unload_MPa,best_cost_MPa,wall_seconds\n";
  double best = 1e300;
  for (const auto& e : log.entries()) {
    const bool simplex = e.stage == "simplex", curve = is_curve_stage(e.stage);
    if (simplex) best = std::min(best, e.cost);
    s += fmt::format("{},{},{:.10g}", e.stage, e.index, e.params[0] * 1e-6);
    for (std::size_t k = 1; k < e.params.size(); ++k) s += fmt::format(",{:.10g}", e.params[k]);
    if (curve)
      s += fmt::format(",{:.10g},{:.10g},{:.10g},{},{:.3f}\n", e.cost * 1e-6, e.cost_load * 1e-6,
                       e.cost_unload * 1e-6, simplex ? fmt::format("{:.10g}", best * 1e-6) : "", e.wall_seconds);
    else
      s += fmt::format(",{:.10g},,,,{:.3f}\n", e.cost * 1e-6, e.wall_seconds);
  }
  return s;
}
// Step 1's window and its check, and the global phase, as tables of fitted.toml.
std::string step1_and_starts_toml(const CalibrationResult& r) {
  std::string s = fmt::format("\n[fit.modulus]\nwindow = [{:.6g}, {:.6g}]\nwindow_linear = {}\nper_law = {}\n"
                              "reference_bond_youngs_modulus_MPa = {:.10g}\nlaw_modulus_MPa = {:.10g}\n"
                              "consistency_rounds = {}\nlast_round_undone = {}\n",
                              r.modulus_window.from, r.modulus_window.to, r.window_linear, r.modulus_per_law,
                              r.elastic_bond_youngs * 1e-6, r.law_modulus * 1e-6, r.consistency_rounds,
                              r.consistency_undone);
  s += fmt::format("\n[fit.starts]\nglobal_points = {}\ncount = {}\nagree = {}\n", r.global_evaluations,
                   r.starts.size(), r.starts_agree);
  return s;
}

std::string step1_markdown(const CalibrationResult& r) {
  std::string md = fmt::format(
      "## Step 1: bond modulus\nMeasured Young's modulus (least-squares slope from {:.3g} % to {:.3g} % strain{}): "
      "**{:.4g} MPa**. Fitted bond modulus E_b = **{:.6g} MPa** (particle E = {:.6g} MPa); the elastic runs gave "
      "{:.4g} MPa ({:+.2f} %) after {} run(s).",
      100 * r.modulus_window.from, 100 * r.modulus_window.to,
      r.linearity_tolerance > 0.0
          ? fmt::format(", the part of {:.3g}-{:.3g} % where the curve is linear to {:.2g} %{}",
                        100 * r.configured_window.from, 100 * r.configured_window.to, 100 * r.linearity_tolerance,
                        r.window_linear ? "" : "; it bends beyond")
          : "",
      r.measured_modulus * 1e-6, r.model.bond_youngs * 1e-6, r.model.particle_youngs() * 1e-6,
      r.simulated_modulus * 1e-6, 100.0 * (r.simulated_modulus / r.measured_modulus - 1.0), r.modulus_runs);
  if (r.law_modulus > 0.0)
    md += fmt::format(" The fitted law's own modulus in that window: {:.4g} MPa ({:+.2f} % of the measured){}.",
                      r.law_modulus * 1e-6, 100.0 * (r.law_modulus / r.measured_modulus - 1.0),
                      r.consistency_rounds ? fmt::format(", after {} round(s) of E_b rescaled and step 2 repeated{}",
                                                         r.consistency_rounds,
                                                         r.consistency_undone
                                                             ? " (the last one fitted the whole curve worse and was "
                                                               "undone: E_b and the law are those of the round before)"
                                                             : "")
                                           : "");
  if (r.modulus_per_law)
    md += fmt::format(" Step 2 gave every law it evaluated its own E_b: the law loaded through that window as the full "
                      "runs load it, and E_b scaled so that its modulus there is the measured one (at the optimum "
                      "{:+.2f} % from the elastic runs' {:.6g} MPa).",
                      100.0 * (r.model.bond_youngs / r.elastic_bond_youngs - 1.0), r.elastic_bond_youngs * 1e-6);
  return md + "\n\n";
}

// How close the fit comes to the curve against how close the model comes to itself.
std::string replicate_markdown(const CalibrationResult& r) {
  if (!r.replicate) return "";
  const double level = replicate_level(*r.replicate, *r.optimum_noise);
  const double n = double(r.replicate->samples.size());
  const double factor = (level - r.replicate->cost) / std::max(r.replicate->sd, r.optimum_noise->sd);
  return fmt::format("Two realisations of the fitted model (1e-9 apart) differ by {:.3g} +- {:.3g} MPa (Eq. 3, {} "
                     "pairs). The replicate level, the 95 % prediction bound of one more such distance, adds {:.3g} "
                     "times the larger of that spread and the cost's (Student's t for {} samples, t_0.975({}) "
                     "sqrt(1 + 1/{})): {:.3g} MPa. The fit's cost {:.3g} MPa is {}.\n\n",
                     r.replicate->cost * 1e-6, r.replicate->sd * 1e-6, r.replicate->samples.size(), factor, n, n - 1,
                     n, level * 1e-6,
                     r.best_cost.total() * 1e-6,
                     r.within_replicate
                         ? "within it: the model reproduces the measured curve as well as it reproduces itself"
                         : fmt::format("{:.2g} times it: model error, or a false valley", r.best_cost.total() / level));
}

std::string starts_markdown(const CalibrationResult& r) {
  if (r.starts.size() < 2) return "";
  std::string md = fmt::format(
      "## Starts\n\n{} searches: from the configured start and from the best points of a {}-point Latin hypercube "
      "over the bounds. {}\n\n| start | from | cost there (MPa) | fitted | cost (MPa) | evaluations | stopped | "
      "within the best's intervals |\n|---|---|---|---|---|---|---|---|\n",
      r.starts.size(), r.global_evaluations,
      r.starts_agree ? "**They agree**: every optimum lies within the intervals of the best."
                     : "**They do not agree**: the cost has more than one valley within the bounds, or the "
                       "searches stopped before their minimum; the result is the lowest optimum found.");
  for (std::size_t s = 0; s < r.starts.size(); ++s) {
    const StartResult& st = r.starts[s];
    md += fmt::format("| {} | {} | {:.5g} | {} | {:.5g} | {} | {} | {} |\n", s + 1, params_text(r.names, st.from),
                      st.from_cost * 1e-6, params_text(r.names, st.fitted), st.cost * 1e-6, st.evaluations,
                      st.stop_reason, st.agrees ? "yes" : st.dismissed ? "no (a false valley: costlier than the best by more "
                                                                          "than twice its excess over the replicate level)"
                                                        : "**no**");
  }
  return md + "\n";
}
// Output space mapping: its steps, as a table of fitted.toml and of the report.
std::string mapping_toml(const CalibrationResult& r) {
  if (r.mapping.empty()) return "";
  const MappingStep& last = r.mapping.back();
  std::string s = fmt::format("\n[fit.space_mapping]\nsteps = {}\nconverged = {}\n", r.mapping.size(),
                              r.mapping_converged);
  if (!std::isnan(last.moved)) s += fmt::format("last_move = {:.6g}\n", last.moved);
  return s;
}

std::string mapping_markdown(const CalibrationResult& r) {
  if (r.mapping.empty()) return "";
  std::string md = fmt::format(
      "## Space mapping\n\nThe search ran on the coarse model, each calibration after the first with its curves "
      "corrected towards the fine model's to first order around the last optimum (the offset and the slopes of fine "
      "minus coarse, from the fine runs at that optimum and at it moved in each parameter); the fine model then "
      "refined from the mapped point with the lowest fine cost. {}\n\n| step | coarse optimum | coarse cost (MPa) | "
      "evaluations | s | largest move | fine cost (MPa) | fine runs | s |\n|---|---|---|---|---|---|---|---|---|\n",
      r.mapping_converged ? "**Converged**: the last step moved every parameter by less than its tolerance."
                          : "**Not converged** within its steps: the refinement starts from the best mapped point.");
  for (std::size_t k = 0; k < r.mapping.size(); ++k) {
    const MappingStep& m = r.mapping[k];
    md += fmt::format("| {} | {} | {:.5g} | {} | {:.0f} | {} | {} | {} | {:.0f} |\n", k, params_text(r.names, m.x),
                      m.coarse_cost * 1e-6, m.coarse_evaluations, m.coarse_seconds,
                      std::isnan(m.moved) ? "" : fmt::format("{:.3g} %", 100 * m.moved),
                      std::isnan(m.fine_cost) ? "(converged)" : fmt::format("{:.5g}", m.fine_cost * 1e-6), m.fine_runs,
                      m.fine_seconds);
  }
  return md + "\n";
}

// A joint curve's columns in its file: as the measured curve's (stress against strain, or force against displacement).
CurveColumns joint_columns(const JointCurve& j) {
  if (j.measured.quantity == CurveQuantity::stress_strain) return {};
  return {"displacement_mm", "force_N", "force_std_N", 1e3, 1.0};
}
const char* unit_of(const JointCurve& j) { return j.measured.quantity == CurveQuantity::stress_strain ? "MPa" : "N mm"; }
double to_unit(const JointCurve& j) { return j.measured.quantity == CurveQuantity::stress_strain ? 1e-6 : 1e3; }
const char* experiment_name(const JointCurve& j) {
  return j.experiment == CurveExperiment::bending ? "bending" : "compression";
}

// Each joint curve's distance at the optimum: as fitted.toml tables, and as the report's table.
std::string joint_toml(const CalibrationResult& r, const CalibrationProblem& p, std::size_t grid) {
  std::string s;
  for (std::size_t k = 0; k < p.joint.size() && k < r.fitted_joint.size(); ++k) {
    const JointCurve& j = p.joint[k];
    const CostTerms t = curve_distance(j.measured.curve, r.fitted_joint[k], grid);
    s += fmt::format("\n[fit.joint.{}]\nexperiment = \"{}\"\nmeasured_curve = \"{}\"\ndensity_kg_m3 = {:.6g}\n"
                     "modulus_ratio = {:.10g}\nweight = {:.6g}\nscale = {:.10g}\ndistance = {:.10g}  # {}\n"
                     "relative_distance = {:.6g}\n",
                     j.name, experiment_name(j), j.measured.path, j.density, j.modulus_ratio, j.weight, j.scale,
                     t.total() * to_unit(j), unit_of(j), t.total() / curve_area(j.measured.curve, grid));
    if (r.posterior && k + 1 < r.posterior->posterior.curves.size()) {  // its own error model in the posterior
      const CurveErrorModel& e = r.posterior->posterior.curves[k + 1];
      const bool stress = j.measured.quantity == CurveQuantity::stress_strain;
      s += fmt::format("posterior_model_error_{} = {:.6g}\nposterior_autocorrelation = {:.4g}\n"
                       "posterior_effective_points = {:.4g}\nposterior_data_points = {}\n",
                       stress ? "MPa" : "N", e.model_error * (stress ? 1e-6 : 1.0), e.autocorrelation,
                       e.effective_points, e.data_points);
    }
  }
  return s;
}

std::string joint_markdown(const CalibrationResult& r, const CalibrationProblem& p, std::size_t grid) {
  if (p.joint.empty()) return "";
  std::string md = fmt::format(
      "## Joint curves\n\nFitted together with `{}` (one bond law; moduli scaled by Eq. 1 to each curve's density): "
      "the cost is that curve's Eq. 3 distance plus each curve's weight x its distance x (area under the measured "
      "curve / area under its own).\n\n| curve | experiment | density (kg/m^3) | E / E_ref | weight | Eq. 3 distance | "
      "/ its area | share of the cost |\n|---|---|---|---|---|---|---|---|\n",
      p.measured.path);
  const CostTerms main = curve_distance(p.measured.curve, r.fitted_curve, grid);
  md += fmt::format("| `{}` | compression | | 1 | 1 | {:.4g} MPa | {:.4f} | {:.1f} % |\n", p.measured.path,
                    main.total() * 1e-6, main.total() / r.measured_area, 100 * main.total() / r.best_cost.total());
  for (std::size_t k = 0; k < p.joint.size() && k < r.fitted_joint.size(); ++k) {
    const JointCurve& j = p.joint[k];
    const CostTerms t = curve_distance(j.measured.curve, r.fitted_joint[k], grid);
    md += fmt::format("| `{}` | {} | {:.4g} | {:.4g} | {:.3g} | {:.4g} {} | {:.4f} | {:.1f} % |\n", j.measured.path,
                      experiment_name(j), j.density, j.modulus_ratio, j.weight, t.total() * to_unit(j), unit_of(j),
                      t.total() / curve_area(j.measured.curve, grid), 100 * j.scale * t.total() / r.best_cost.total());
  }
  for (const JointCurve& j : p.joint) md += fmt::format("\n![{0}: measured and fitted](joint_{0}.png)\n", j.name);
  return md + "\n";
}
}  // namespace

CalibrationOutputs write_calibration_outputs(const std::string& dir, const CalibrationResult& r,
                                             const CalibrationProblem& p, const EvaluationLog& log,
                                             const std::string& config_path, const std::string& config_text,
                                             const std::vector<std::uint64_t>& seeds,
                                             const std::vector<std::string>& warnings) {
  std::filesystem::create_directories(dir);
  CalibrationOutputs o;
  auto path = [&](const char* name) { return (std::filesystem::path(dir) / name).string(); };
  o.fitted_toml = path("fitted.toml"), o.history_csv = path("history.csv"), o.cost_png = path("cost.png");
  o.report_md = path("report.md");

  std::string fitted = fmt::format(
      "# Fitted by `aerobpm calibrate {}` (aerobpm {}) against {}.\n"
      "# Load it with `aerobpm compress CONFIG --model fitted.toml` or name it in a predict config.\n",
      config_path, AEROBPM_VERSION, p.measured.path);
  fitted += model_toml(r.model);
  fitted += fmt::format(
      "\n[fit]\nmeasured_curve = \"{}\"\ncost_MPa = {:.10g}\nstart_cost_MPa = {:.10g}\nrelative_cost = {:.6g}\n"
      "measured_modulus_MPa = {:.10g}\nsimulated_modulus_MPa = {:.10g}\nmethod = \"{}\"\nevaluations = {}\n"
      "stop_reason = \"{}\"\n",
      p.measured.path, r.best_cost.total() * 1e-6, r.start_cost.total() * 1e-6, r.best_cost.total() / r.measured_area,
      r.measured_modulus * 1e-6, r.simulated_modulus * 1e-6, method_name(r.method), r.evaluations, r.stop_reason);
  fitted += step1_and_starts_toml(r);
  fitted += mapping_toml(r);
  fitted += uncertainty_toml(r);
  fitted += posterior_toml(r);
  fitted += joint_toml(r, p, kReportGrid);
  OutputSet set;  // every file of the calibration's outputs replaced at once, or none
  set.write(o.fitted_toml, fitted);
  set.write(o.history_csv, history_csv(log, r.names));

  const ResultPaths fit = write_results(set, dir, "fit", r.fitted_curve, r.fitted_runs,
                                        {"calibration fit", config_text, seeds, {}});
  o.fit_csv = fit.csv, o.fit_png = fit.png;
  plot_curves(set, fit.png, {{"measured", p.measured.path}, {"fitted (mean of specimens)", fit.csv}},
              fmt::format("calibration: {}{}", params_text(r.names, r.fitted), verdicts_text(r.intervals)));
  for (std::size_t k = 0; k < p.joint.size() && k < r.fitted_joint.size(); ++k) {
    const JointCurve& j = p.joint[k];
    const std::string csv = path(("joint_" + j.name + ".csv").c_str()), png = path(("joint_" + j.name + ".png").c_str());
    set.write(csv, curve_csv(r.fitted_joint[k], {"joint curve " + j.name + " at the optimum (mean of specimens)"},
                             joint_columns(j)));
    plot_curves(set, png, {{"measured", j.measured.path}, {"fitted (mean of specimens)", csv}},
                fmt::format("joint curve {}: {}", j.name, params_text(r.names, r.fitted)));
  }
  if (!run_python_script("plot_history.py", {set.staged(o.history_csv), set.external(o.cost_png)})) o.cost_png.clear();
  bool posterior_plotted = false;
  if (r.posterior) {
    o.posterior_csv = path("posterior.csv"), o.posterior_png = path("posterior.png");
    set.write(o.posterior_csv, posterior_csv(r));
    posterior_plotted = run_python_script("plot_posterior.py", {set.staged(o.posterior_csv), set.external(o.posterior_png)});
    if (!posterior_plotted) o.posterior_png.clear();
  }

  std::string md = fmt::format("# Calibration report\n\nConfig `{}`, measured curve `{}`, {} specimen(s) (seeds:",
                               config_path, p.measured.path, p.specimens.size());
  for (auto s : seeds) md += fmt::format(" {}", s);
  md += fmt::format("), aerobpm {}.\n\n", AEROBPM_VERSION);
  md += step1_markdown(r);
  md += fmt::format("## Step 2: {}\n| | start | fitted |\n|---|---|---|\n", method_title(r.method));
  for (std::size_t k = 0; k < r.names.size(); ++k)
    md += fmt::format("| {} | {:.6g} | **{:.6g}** |\n", r.names[k], r.start[k], r.fitted[k]);
  md += fmt::format(
      "| Eq. 3 cost (MPa) | {:.5g} | **{:.5g}** |\n| cost / area under the measured curve | {:.3f} | **{:.4f}** |\n\n"
      "Loading part of the cost {:.4g} MPa, unloading part {:.4g} MPa. {} evaluations ({} replayed from the log), "
      "stopped: {}. Wall time {:.0f} s.\n\n![measured and fitted curves](fit.png)\n\n![cost history](cost.png)\n\n",
      r.start_cost.total() * 1e-6, r.best_cost.total() * 1e-6, r.start_cost.total() / r.measured_area,
      r.best_cost.total() / r.measured_area, r.best_cost.load * 1e-6, r.best_cost.unload * 1e-6, r.evaluations,
      r.replayed, r.stop_reason, r.wall_seconds);
  md += mapping_markdown(r);
  md += starts_markdown(r);
  if (r.optimum_noise)
    md += fmt::format("## What the curve determines\n\nA quadratic model of the cost fitted to a design of +-{:.3g} % "
                      "around the optimum and the logged evaluations near it; each interval is where the cost, "
                      "minimised over the other parameters, stays within the threshold below.\n\n",
                      100 * r.design_step) +
          replicate_markdown(r) + intervals_markdown(r.intervals, *r.optimum_noise, r.interval_threshold, r.interval_threshold_source);
  md += joint_markdown(r, p, kReportGrid);
  md += posterior_markdown(r, posterior_plotted);
  md += warnings_markdown(warnings);
  md += "Files: `fitted.toml` (the model), `history.csv` (every evaluation), `fit.csv` / `fit.h5` / `fit.xdmf` (the "
        "fitted curve and final states), `log.csv` (the resumable evaluation log)" +
        std::string(r.posterior ? ", `posterior.csv` (samples of the posterior)" : "") + ".\n";
  set.write(o.report_md, md);
  set.commit();
  return o;
}

}  // namespace aerobpm
