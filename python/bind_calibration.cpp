// Calibration: measured curves, the Eq. 3 distance and cost, the two-step calibration of a config and the
// prediction of other densities, each the library function the command line calls.
#include <pybind11/stl.h>

#include <optional>
#include <string>

#include "calibrate/calibration_job.hpp"
#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/prediction_job.hpp"
#include "calibrate/uncertainty.hpp"
#include "experiments/compression_config.hpp"
#include "python/experiment_objects.hpp"

namespace aerobpm::python {

namespace {

const Curve& curve_argument(const py::object& c) {
  if (py::isinstance<MeasuredCurve>(c)) return c.cast<const MeasuredCurve&>().curve;
  return c.cast<const Curve&>();
}

py::dict interval_dict(const ParameterInterval& i) {
  py::dict d;
  d["value"] = i.value;
  d["lower"] = i.lower ? py::object(py::float_(*i.lower)) : py::object(py::none());
  d["upper"] = i.upper ? py::object(py::float_(*i.upper)) : py::object(py::none());
  d["profile_half_width"] = i.profile_half_width;
  d["conditional_half_width"] = i.conditional_half_width;
  d["verdict"] = to_string(i.verdict);
  d["reason"] = i.reason;
  return d;
}

// The posterior (posterior.hpp) as plain Python: per parameter its summary, the correlations, the error model,
// the samples as an array (samples x parameters).
py::object posterior_object(const std::optional<PosteriorResult>& r) {
  if (!r) return py::none();
  const Posterior& p = r->posterior;
  py::dict d, params;
  for (std::size_t j = 0; j < p.parameters.size(); ++j) {
    const ParameterPosterior& q = p.parameters[j];
    py::dict e;
    e["mean"] = q.mean, e["median"] = q.median, e["sd"] = q.sd, e["lower_90"] = q.lower, e["upper_90"] = q.upper;
    e["region"] = py::make_tuple(p.region.lower[j], p.region.upper[j]);
    e["cut_by_region"] = q.reaches_edge;
    params[py::str(q.name)] = e;
  }
  d["parameters"] = params;
  d["correlation"] = p.correlation;
  d["model_error"] = p.model_error, d["autocorrelation"] = p.autocorrelation;
  d["effective_points"] = p.effective_points, d["data_points"] = p.data_points;
  d["surrogate_rms"] = p.surrogate_rms, d["prediction_rms"] = p.prediction_rms;
  d["runs"] = r->runs, d["passes"] = r->passes;
  std::vector<double> flat;
  for (const auto& x : p.samples) flat.insert(flat.end(), x.begin(), x.end());
  d["samples"] = copy_of(flat).attr("reshape")(p.samples.size(), p.parameters.size());
  py::list checks;
  for (const PosteriorCheck& c : r->checks) checks.append(py::make_tuple(c.x, c.rms));
  d["checks"] = checks;
  return d;
}

// The evaluation log as columns: stage and index, each parameter, the costs and wall times.
py::dict history_dict(const std::vector<Evaluation>& rows, const std::vector<std::string>& parameters) {
  py::dict d;
  py::list stages;
  std::vector<long> index;
  std::vector<std::vector<double>> params(parameters.size());
  std::vector<double> cost, load, unload, seconds;
  for (const Evaluation& e : rows) {
    stages.append(e.stage);
    index.push_back(e.index);
    for (std::size_t k = 0; k < parameters.size(); ++k) params[k].push_back(e.params[k]);
    cost.push_back(e.cost), load.push_back(e.cost_load), unload.push_back(e.cost_unload), seconds.push_back(e.wall_seconds);
  }
  d["stage"] = py::module_::import("numpy").attr("array")(stages, "U16");
  d["index"] = copy_of(index);
  for (std::size_t k = 0; k < parameters.size(); ++k) d[py::str(parameters[k])] = copy_of(params[k]);
  d["cost"] = copy_of(cost), d["cost_load"] = copy_of(load), d["cost_unload"] = copy_of(unload);
  d["wall_seconds"] = copy_of(seconds);
  return d;
}

py::dict files_dict(const CalibrationOutputs& f) {
  py::dict d;
  d["fitted_toml"] = f.fitted_toml, d["history_csv"] = f.history_csv, d["fit_csv"] = f.fit_csv;
  d["fit_png"] = f.fit_png, d["cost_png"] = f.cost_png, d["report_md"] = f.report_md;
  d["posterior_csv"] = f.posterior_csv, d["posterior_png"] = f.posterior_png;
  return d;
}

void bind_results(py::module_& m) {
  py::class_<MeasuredCurve>(m, "MeasuredCurve", "A measured load/unload curve read from CSV (SI inside).")
      .def_readonly("path", &MeasuredCurve::path)
      .def_readonly("curve", &MeasuredCurve::curve)
      .def_readonly("metadata", &MeasuredCurve::metadata, "the '# key = value' lines of its header");
  py::class_<CostTerms>(m, "CostTerms", "The Eq. 3 areas between two curves (Pa): loading and unloading branch.")
      .def_readonly("load", &CostTerms::load)
      .def_readonly("unload", &CostTerms::unload)
      .def_property_readonly("total", &CostTerms::total)
      .def("__repr__", [](const CostTerms& t) {
        return "CostTerms(load=" + py::repr(py::float_(t.load)).cast<std::string>() +
               ", unload=" + py::repr(py::float_(t.unload)).cast<std::string>() + ")";
      });
  py::class_<CalibrationJobResult>(m, "CalibrationResult", "What `aerobpm calibrate` found and wrote.")
      .def_property_readonly("model", [](const CalibrationJobResult& r) { return r.result.model; }, "the fitted model")
      .def_property_readonly("fitted", [](const CalibrationJobResult& r) {
        py::dict d;
        for (std::size_t k = 0; k < r.result.names.size(); ++k) d[py::str(r.result.names[k])] = r.result.fitted[k];
        return d;
      }, "the fitted parameters by key")
      .def_property_readonly("cost", [](const CalibrationJobResult& r) { return r.result.best_cost; })
      .def_property_readonly("start_cost", [](const CalibrationJobResult& r) { return r.result.start_cost; })
      .def_property_readonly("measured_area", [](const CalibrationJobResult& r) { return r.result.measured_area; })
      .def_property_readonly("evaluations", [](const CalibrationJobResult& r) { return r.result.evaluations; })
      .def_property_readonly("replayed", [](const CalibrationJobResult& r) { return r.result.replayed; })
      .def_property_readonly("stop_reason", [](const CalibrationJobResult& r) { return r.result.stop_reason; })
      .def_property_readonly("starts_agree", [](const CalibrationJobResult& r) { return r.result.starts_agree; })
      .def_property_readonly("verdicts", [](const CalibrationJobResult& r) {
        py::dict d;
        for (const ParameterInterval& i : r.result.intervals) d[py::str(i.name)] = interval_dict(i);
        return d;
      }, "per fitted parameter: value, interval, half-widths, verdict (determined, weakly, not determined), reason")
      .def_property_readonly("posterior", [](const CalibrationJobResult& r) { return posterior_object(r.result.posterior); },
                             "the posterior (dict: parameters with mean, median, sd, lower_90, upper_90, region; "
                             "correlation; model_error (Pa); samples), or None")
      .def_property_readonly("fitted_curve", [](const CalibrationJobResult& r) { return r.result.fitted_curve; })
      .def_property_readonly("joint", [](const CalibrationJobResult& r) {
        py::list l;
        for (const JointFit& j : r.joint) {
          py::dict d;
          d["name"] = j.name, d["experiment"] = j.experiment, d["measured_curve"] = j.measured_curve;
          d["density"] = j.density, d["modulus_ratio"] = j.modulus_ratio, d["weight"] = j.weight;
          d["scale"] = j.scale, d["distance"] = j.distance, d["curve"] = j.curve;
          l.append(d);
        }
        return l;
      }, "per [[calibration.curve]]: name, experiment, measured_curve, density (kg/m^3), modulus_ratio, weight, "
         "scale, distance (CostTerms, the curve's own SI units) and the fitted curve")
      .def_property_readonly("history", [](const CalibrationJobResult& r) { return history_dict(r.history, r.parameters); },
                             "every evaluation of the log (log.csv) as columns")
      .def_property_readonly("files", [](const CalibrationJobResult& r) { return files_dict(r.files); })
      .def_property_readonly("wall_seconds", [](const CalibrationJobResult& r) { return r.result.wall_seconds; });
  py::class_<PredictionItem>(m, "Prediction", "One predicted density.")
      .def_property_readonly("name", [](const PredictionItem& p) { return p.target.name; })
      .def_property_readonly("density", [](const PredictionItem& p) { return p.target.density; }, "kg/m^3")
      .def_readonly("modulus_ratio", &PredictionItem::modulus_ratio)
      .def_readonly("model", &PredictionItem::model)
      .def_readonly("result", &PredictionItem::run)
      .def_readonly("simulated_modulus", &PredictionItem::simulated_modulus)
      .def_readonly("measured_modulus", &PredictionItem::measured_modulus)
      .def_readonly("residual_strain", &PredictionItem::residual_strain)
      .def_readonly("cost", &PredictionItem::cost, "Eq. 3 distance to the target's measured curve (None without one)")
      .def_property_readonly("band", [](const PredictionItem& p) -> py::object {
        if (!p.band) return py::none();
        py::dict d;
        d["samples"] = p.band->samples;
        d["lower"] = p.band->lower, d["median"] = p.band->median, d["upper"] = p.band->upper;
        d["median_cost"] = p.band->median_cost ? py::cast(*p.band->median_cost) : py::none();
        d["inside_share"] = p.band->inside_share;
        return d;
      }, "the prediction band ([prediction] band_samples): lower, median, upper (5/50/95 % curves), median_cost, "
         "inside_share (of the measured points), or None");
}

// The output folder of a command that writes files: `output`, or the config's [output] directory; a dict has no
// file name to make the default results/<name> of.
std::string output_folder(const Document& d, const py::object& output) {
  if (!output.is_none()) return path_string(output);
  if (!d.from_file && !d.root.table("output").has("directory"))
    throw std::invalid_argument("output: a config given as a dict needs output= or [output] directory");
  return "";
}

}  // namespace

void bind_calibration(py::module_& m) {
  bind_results(m);
  m.def("read_curve", [](const py::object& path, bool loading_only) {
    return read_measured_curve(path_string(path), loading_only ? RequiredBranches::loading : RequiredBranches::both);
  }, py::arg("path"), py::arg("loading_only") = false,
     "A measured curve (CSV: strain, stress_MPa[, stress_std_MPa], branch), checked as the commands check it.");
  m.def("distance", [](const py::object& a, const py::object& b, std::size_t grid_points) {
    return curve_distance(curve_argument(a), curve_argument(b), grid_points);
  }, py::arg("reference"), py::arg("other"), py::arg("grid_points") = CalibrationSpec{}.cost_grid,
     "The Eq. 3 distance between two curves, as `aerobpm distance A B` computes it (A the reference).");
  m.def("area", [](const py::object& c, std::size_t grid_points) { return curve_area(curve_argument(c), grid_points); },
        py::arg("curve"), py::arg("grid_points") = CalibrationSpec{}.cost_grid, "The area under a curve (both branches).");
  m.def("cost", [](const py::object& params, const py::object& measured, const py::object& specimens,
                   const py::object& model, const py::object& protocol, const py::object& names,
                   const py::object& bond_youngs, std::size_t grid_points) {
    ModelSpec mod = with_params(model_argument(model), params, names);
    if (!bond_youngs.is_none()) mod.bond_youngs = bond_youngs.cast<double>();
    const std::vector<Specimen> s = specimens_argument(specimens);
    const CompressionProtocol p = compression_argument(protocol);
    const Curve& target = curve_argument(measured);
    py::gil_scoped_release release;
    return curve_distance(target, run_compression_ensemble(s, mod, p.spec).mean, grid_points).total();
  }, py::arg("params"), py::arg("measured"), py::arg("specimens"), py::arg("model") = py::none(),
     py::arg("protocol") = py::none(), py::kw_only(), py::arg("names") = py::none(),
     py::arg("bond_youngs") = py::none(), py::arg("grid_points") = CalibrationSpec{}.cost_grid,
     "The Eq. 3 cost (Pa) of the law parameters `params` (dict, or a sequence in the order of names) against "
     "`measured` (a Curve or MeasuredCurve): the compression of the specimens with the model at those "
     "parameters (and E_b = bond_youngs in Pa, when given), as a calibration evaluates it.");
  m.def("calibrate", [](const py::object& config, const py::object& output, bool restart, const py::object& start,
                        const py::object& initial_step, const py::object& base_dir) {
    Document d = read_document(config, base_dir);
    CalibrationOverrides o;
    o.output = output_folder(d, output);
    o.restart = restart;
    o.start_model = start.is_none() ? "" : path_string(start);
    if (!initial_step.is_none()) o.initial_step = initial_step.cast<double>();
    const CalibrationJob job = read_calibration_job(d.root, d.path, d.base_dir, o);
    py::gil_scoped_release release;
    return run_calibration_job(job);
  }, py::arg("config"), py::arg("output") = py::none(), py::arg("restart") = false, py::arg("start") = py::none(),
     py::arg("initial_step") = py::none(), py::arg("base_dir") = py::none(),
     "`aerobpm calibrate CONFIG`: the two-step fit, resumable from <output>/log.csv; writes fitted.toml, the "
     "history, the figures and the report, and returns them.");
  m.def("predict", [](const py::object& config, const py::object& model, const py::object& output,
                      const py::object& base_dir) {
    Document d = read_document(config, base_dir);
    ExperimentOverrides o{model.is_none() ? "" : path_string(model), output_folder(d, output)};
    const PredictionJob job = read_prediction_job(d.root, d.path, d.base_dir, o);
    py::gil_scoped_release release;
    return run_prediction_job(job).items;
  }, py::arg("config"), py::arg("model") = py::none(), py::arg("output") = py::none(), py::arg("base_dir") = py::none(),
     "`aerobpm predict CONFIG`: Eq. 1 fitted, every target density predicted; writes its files and returns the "
     "predictions.");
}

}  // namespace aerobpm::python
