// Experiments: the model and the protocols read from configs (or dicts), compression and bending of a list of
// specimens, and their results (the mean curve, each run's curve, summary and final state) as NumPy arrays.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>

#include "experiments/bending.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/bending_job.hpp"
#include "experiments/curve.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/compression_job.hpp"
#include "experiments/model_file.hpp"
#include "experiments/specimen_source.hpp"
#include "io/atomic_file.hpp"
#include "python/experiment_objects.hpp"

namespace aerobpm::python {

namespace {

using BendingProtocol = Protocol<BendingSpec>;

// The values of a declared table in its config units (what a TOML file would give).
template <class T>
py::dict fields_dict(Fields<T> fields, const T& object) {
  py::dict d;
  visit_fields(fields, object, [&](const ParamSpec& spec, const auto& v) {
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>) d[py::str(std::string(spec.key))] = v / spec.to_si;
    else d[py::str(std::string(spec.key))] = v;
  });
  return d;
}

// [key] of a document, its unknown keys refused; the other tables of the document are left alone (a whole
// experiment config can give its model and its protocol).
template <class Spec, class Read>
Protocol<Spec> read_protocol(const py::object& config, const py::object& base_dir, const char* key, Read&& read) {
  Document doc = read_document(config.is_none() ? py::dict() : config, base_dir);  // None: the defaults
  Spec spec = read(doc.root);
  doc.root.table(key).finish();
  return {spec, doc.root};
}

ModelSpec read_model_tables(const py::object& config, const py::object& base_dir) {
  Document doc = read_document(config.is_none() ? py::dict() : config, base_dir);  // None: the defaults
  ModelSpec m = read_model(doc.root);
  doc.root.table("model").finish();
  doc.root.table("solver").finish();
  return m;
}

// A curve's two branches one after the other, as the CSV files hold them.
py::array_t<double> joined(const Curve& c, std::vector<double> CurveBranch::*column) {
  std::vector<double> v = c.load.*column;
  v.insert(v.end(), (c.unload.*column).begin(), (c.unload.*column).end());
  return copy_of(v);
}

py::array branch_names(const Curve& c) {
  const py::module_ numpy = py::module_::import("numpy");
  return numpy.attr("repeat")(numpy.attr("array")(py::make_tuple("load", "unload")),
                              py::make_tuple(c.load.size(), c.unload.size()));
}

py::array_t<std::uint32_t> final_bonds(const FinalState& f) { return pairs_array(f.bond_first, f.bond_second); }

void bind_curves(py::module_& m) {
  py::class_<CurveBranch>(m, "CurveBranch", "One branch of a curve: views of its arrays (SI: strain, stress in Pa; "
                                            "bending: displacement in m, force in N).")
      .def_property_readonly("strain", array_getter<CurveBranch>([](const CurveBranch& b) -> auto& { return b.strain; }))
      .def_property_readonly("stress", array_getter<CurveBranch>([](const CurveBranch& b) -> auto& { return b.stress; }))
      .def_property_readonly("std", array_getter<CurveBranch>([](const CurveBranch& b) -> auto& { return b.stress_std; }))
      .def("__len__", &CurveBranch::size);
  py::class_<Curve>(m, "Curve", "A load/unload curve (SI units: stress in Pa), its branches one after the other in "
                                "strain, stress, std and branch, as the CSV files hold them.")
      .def_readonly("load", &Curve::load)
      .def_readonly("unload", &Curve::unload)
      .def_property_readonly("strain", [](const Curve& c) { return joined(c, &CurveBranch::strain); })
      .def_property_readonly("stress", [](const Curve& c) { return joined(c, &CurveBranch::stress); })
      .def_property_readonly("std", [](const Curve& c) { return joined(c, &CurveBranch::stress_std); })
      .def_property_readonly("branch", &branch_names, "'load' or 'unload' for each point")
      .def("to_csv", [](const Curve& c, const py::object& path) {
        write_file_atomically(path_string(path), curve_csv(c, {"written by the aerobpm Python module"}));
      }, py::arg("path"), "write the CSV of `aerobpm compress` (strain, stress_MPa, stress_std_MPa, branch)")
      .def("__repr__", [](const Curve& c) {
        return "<aerobpm.Curve: " + std::to_string(c.load.size()) + " load, " + std::to_string(c.unload.size()) +
               " unload points>";
      });
}

void bind_run_parts(py::module_& m) {
  py::class_<RunSummary> summary(m, "RunSummary", "What a run did (the fields of the result files' summaries).");
  summary.def("as_dict", [](const RunSummary& s) {
    py::dict d;
    for (const auto& [name, value] : summary_fields(s)) d[py::str(name)] = value;
    return d;
  }, "the fields with their units in the names, as the HDF5 result stores them");
  summary.def("__repr__", [](const RunSummary& s) {
    std::string text = "RunSummary(";
    for (const auto& [name, value] : summary_fields(s)) text += name + "=" + py::repr(py::float_(value)).cast<std::string>() + ", ";
    return text.substr(0, text.size() - 2) + ")";
  });
  summary.def_readonly("particles", &RunSummary::particles).def_readonly("bonds", &RunSummary::bonds)
      .def_readonly("steps", &RunSummary::steps).def_readonly("wall_seconds", &RunSummary::wall_seconds)
      .def_readonly("simulated_seconds", &RunSummary::simulated_seconds).def_readonly("dt_min", &RunSummary::dt_min)
      .def_readonly("dt_max", &RunSummary::dt_max).def_readonly("bonds_collapsed", &RunSummary::bonds_collapsed)
      .def_readonly("bonds_broken", &RunSummary::bonds_broken)
      .def_readonly("neighbor_builds", &RunSummary::neighbor_builds)
      .def_readonly("contact_list_refreshes", &RunSummary::contact_list_refreshes)
      .def_readonly("max_kinetic_ratio", &RunSummary::max_kinetic_ratio)
      .def_readonly("kinetic_ratio_from", &RunSummary::kinetic_ratio_from)
      .def_readonly("final_kinetic_ratio", &RunSummary::final_kinetic_ratio)
      .def_readonly("turn_strain", &RunSummary::turn_strain).def_readonly("residual_strain", &RunSummary::residual_strain)
      .def_readonly("peak_force", &RunSummary::peak_force).def_readonly("height", &RunSummary::height)
      .def_readonly("area", &RunSummary::area).def_readonly("max_energy_excess", &RunSummary::max_energy_excess);

  using F = FinalState;
  py::class_<FinalState>(m, "FinalState", "The specimen at the end of a run (views, SI units).")
      .def_property_readonly("positions", array_getter<F>([](const F& f) -> auto& { return f.position; }), "(N, 3) float64, m")
      .def_property_readonly("radii", array_getter<F>([](const F& f) -> auto& { return f.radius; }))
      .def_property_readonly("bonds", &final_bonds, "(M, 2) uint32 (a copy)")
      .def_property_readonly("bond_status", array_getter<F>([](const F& f) -> auto& { return f.bond_status; }),
                             "(M,) uint8: 0 intact, 1 collapsed, 2 broken (kernel/bonds.hpp)")
      .def_property_readonly("bond_strain", array_getter<F>([](const F& f) -> auto& { return f.bond_strain; }),
                             "(M,) float64: (L - L0) / L0")
      .def_property_readonly("bond_lengths0", array_getter<F>([](const F& f) -> auto& { return f.bond_length0; }))
      .def_property_readonly("bond_radii", array_getter<F>([](const F& f) -> auto& { return f.bond_radius; }));

  py::class_<CompressionRun>(m, "CompressionRun", "One specimen's compression.")
      .def_readonly("curve", &CompressionRun::curve)
      .def_readonly("summary", &CompressionRun::summary)
      .def_readonly("final_state", &CompressionRun::final_state);
  py::class_<BendingRun>(m, "BendingRun", "One specimen's bending: force (N) against displacement (m).")
      .def_readonly("curve", &BendingRun::curve)
      .def_readonly("support_a", &BendingRun::support_a)
      .def_readonly("support_b", &BendingRun::support_b)
      .def_readonly("broken", &BendingRun::broken)
      .def_readonly("summary", &BendingRun::summary)
      .def_readonly("final_state", &BendingRun::final_state);
}

template <class Run>
void bind_ensemble(py::module_& m, const char* name) {
  py::class_<Ensemble<Run>>(m, name, "The runs of an experiment on K specimens and their mean curve.")
      .def_readonly("curve", &Ensemble<Run>::mean, "mean over the specimens, with their standard deviation")
      .def_readonly("runs", &Ensemble<Run>::runs)
      .def_readonly("wall_seconds", &Ensemble<Run>::wall_seconds)
      .def_readonly("parallel_specimens", &Ensemble<Run>::parallel_specimens);
}

// Runs an ensemble with the GIL released; callback(task, fraction, status) reports progress.
template <class RunEnsemble>
auto run_released(const std::vector<Specimen>& specimens, const py::object& callback, RunEnsemble&& run) {
  std::optional<Progress> listened;
  if (!callback.is_none()) listened.emplace(progress_listener(callback), specimens.size());
  Progress& progress = listened ? *listened : Progress::silent();
  py::gil_scoped_release release;
  return run(progress);
}

void bind_protocols(py::module_& m) {
  py::class_<ModelSpec>(m, "Model", "The material model of a run: the [model] and [solver] tables of a config.")
      .def(py::init(&read_model_tables), py::arg("config") = py::none(), py::arg("base_dir") = py::none(),
           "[model] and [solver] of a config (TOML path or dict); other tables of it are ignored")
      .def_property_readonly("bond_law", [](const ModelSpec& s) { return std::string(bond_law_name(s.bond_law)); })
      .def_property_readonly("params", [](const ModelSpec& s) {
        py::dict d;
        for (std::size_t k = 0; k < parameter_count(s.bond_law); ++k)
          d[py::str(std::string(parameter_spec(s.bond_law, k).key))] =
              parameter(s.bond_law, k) / parameter_spec(s.bond_law, k).to_si;
        return d;
      }, "the bond law's parameters by key, in the keys' units (as in [model.<law>])")
      .def_readonly("bond_youngs", &ModelSpec::bond_youngs, "E_b, Pa")
      .def("with_params", [](const ModelSpec& s, const py::object& params, const py::object& names,
                             const py::object& bond_youngs) {
        ModelSpec out = with_params(s, params, names);
        if (!bond_youngs.is_none()) {
          // In Pa as given (the calibration log's column), after the range check of its key in MPa.
          const double pa = bond_youngs.cast<double>();
          option_value(declared(model_material_params(), "bond_youngs_modulus_MPa"), pa / units::MPa, "bond_youngs");
          out.bond_youngs = pa;
        }
        return out;
      }, py::arg("params"), py::arg("names") = py::none(), py::arg("bond_youngs") = py::none(),
         "a copy with these law parameters (dict, or a sequence in the order of names; the keys' units) and E_b (Pa)")
      .def("scaled", &ModelSpec::scaled, py::arg("factor"), "a copy with the bond and particle moduli multiplied")
      .def("with_file", [](const ModelSpec& s, const py::object& path) { return with_model_file(s, path_string(path)); },
           py::arg("path"), "the material of a model file (fitted.toml) with this model's effects and solver")
      .def("__repr__", [](const ModelSpec& s) {
        std::string text = "<aerobpm.Model " + std::string(bond_law_name(s.bond_law)) + ":";
        for (std::size_t k = 0; k < parameter_count(s.bond_law); ++k)
          text += " " + std::string(parameter_spec(s.bond_law, k).key) + "=" +
                  py::repr(py::float_(parameter(s.bond_law, k))).cast<std::string>();
        return text + " E_b=" + py::repr(py::float_(s.bond_youngs)).cast<std::string>() + " Pa>";
      });

  py::class_<CompressionProtocol>(m, "Compression", "The load/unload compression: the [compression] table of a config.")
      .def(py::init([](const py::object& config, const py::object& base_dir) {
        return read_protocol<CompressionSpec>(config, base_dir, "compression", read_compression_spec);
      }), py::arg("config") = py::none(), py::arg("base_dir") = py::none())
      .def_property_readonly("keys", [](const CompressionProtocol& p) { return fields_dict(compression_params(), p.spec); },
                             "every key of [compression] with its value, in config units");
  py::class_<BendingProtocol>(m, "Bending", "Three-point bending: the [bending] table of a config.")
      .def(py::init([](const py::object& config, const py::object& base_dir) {
        return read_protocol<BendingSpec>(config, base_dir, "bending", read_bending_spec);
      }), py::arg("config") = py::none(), py::arg("base_dir") = py::none())
      .def_property_readonly("keys", [](const BendingProtocol& p) { return fields_dict(bending_params(), p.spec); });
}

template <class Job, class ProtocolT>
void bind_setup(py::module_& m, const char* name, const char* doc) {
  py::class_<Job>(m, name, doc)
      .def_property_readonly("model", [](const Job& j) { return j.config.model; })
      .def_property_readonly("protocol", [](const Job& j) { return ProtocolT{j.spec, j.config.root}; })
      .def_property_readonly("output_directory", [](const Job& j) { return j.config.output.directory; })
      .def_property_readonly("measured_curve", [](const Job& j) { return j.config.output.measured_curve; })
      .def("specimens", [](const Job& j) {
        std::vector<std::shared_ptr<Specimen>> out;
        std::vector<Specimen> made;
        {
          py::gil_scoped_release release;
          made = make_specimens(j.config.specimens);
        }
        for (Specimen& x : made) out.push_back(std::make_shared<Specimen>(std::move(x)));
        return out;
      }, "the [specimen] table's specimens: generated from its config and seeds, or loaded from its files");
}

}  // namespace

ModelSpec model_argument(const py::object& model) {
  if (py::isinstance<ModelSpec>(model)) return model.cast<ModelSpec>();
  return read_model_tables(model, py::none());
}

CompressionProtocol compression_argument(const py::object& protocol) {
  if (py::isinstance<CompressionProtocol>(protocol)) return protocol.cast<CompressionProtocol>();
  return read_protocol<CompressionSpec>(protocol, py::none(), "compression", read_compression_spec);
}

std::vector<Specimen> specimens_argument(const py::object& specimens) {
  std::vector<Specimen> out;
  if (py::isinstance<Specimen>(specimens)) out.push_back(specimens.cast<const Specimen&>());
  else
    for (const py::handle s : specimens) out.push_back(s.cast<const Specimen&>());
  if (out.empty()) throw std::invalid_argument("specimens: none given (a Specimen or a list of them)");
  return out;
}

ModelSpec with_params(ModelSpec m, const py::object& params, const py::object& names) {
  std::vector<std::string> keys;
  for (std::size_t k = 0; k < parameter_count(m.bond_law); ++k) keys.emplace_back(parameter_spec(m.bond_law, k).key);
  const auto index_of = [&](const std::string& name) {
    const auto it = std::find(keys.begin(), keys.end(), name);
    if (it == keys.end()) {
      std::string known;
      for (const auto& k : keys) known += " " + k;
      throw std::invalid_argument("params: '" + name + "' is no parameter of the bond law " +
                                  std::string(bond_law_name(m.bond_law)) + " (its parameters:" + known + ")");
    }
    return std::size_t(it - keys.begin());
  };
  const auto set = [&](const std::string& name, double value) {
    const std::size_t k = index_of(name);
    const ParamSpec& spec = parameter_spec(m.bond_law, k);
    set_parameter(m.bond_law, k, option_value(spec, value, "params: " + name));
  };
  if (py::isinstance<py::dict>(params)) {
    for (const auto& [k, v] : params.cast<py::dict>()) set(k.cast<std::string>(), v.cast<double>());
    return m;
  }
  const std::vector<std::string> order = names.is_none() ? keys : names.cast<std::vector<std::string>>();
  const std::vector<double> values = py::module_::import("numpy").attr("asarray")(params, "float64")
                                         .attr("tolist")().cast<std::vector<double>>();
  if (values.size() != order.size())
    throw std::invalid_argument("params: " + std::to_string(values.size()) + " values for " +
                                std::to_string(order.size()) + " names");
  for (std::size_t k = 0; k < order.size(); ++k) set(order[k], values[k]);
  return m;
}

Progress::Listener progress_listener(const py::object& callback) {
  return [callback](std::size_t task, double fraction, const std::string& status) {
    py::gil_scoped_acquire gil;
    callback(task, fraction, status);
  };
}

void bind_experiments(py::module_& m) {
  bind_curves(m);
  bind_run_parts(m);
  bind_ensemble<CompressionRun>(m, "CompressionResult");
  bind_ensemble<BendingRun>(m, "BendingResult");
  bind_protocols(m);
  bind_setup<CompressionJob, CompressionProtocol>(
      m, "CompressionSetup", "A compression config read whole, as `aerobpm compress` reads it.");
  bind_setup<BendingJob, BendingProtocol>(m, "BendingSetup", "A bending config read whole, as `aerobpm bend` reads it.");

  m.def("read_compression", [](const py::object& config, const py::object& base_dir) {
    Document d = read_document(config, base_dir);
    return read_compression_job(read_experiment_config(d.root, d.path, d.base_dir));
  }, py::arg("config"), py::arg("base_dir") = py::none(),
     "A compression config (TOML path or dict) read and checked whole: .model, .protocol, .specimens().");
  m.def("read_bending", [](const py::object& config, const py::object& base_dir) {
    Document d = read_document(config, base_dir);
    return read_bending_job(read_experiment_config(d.root, d.path, d.base_dir));
  }, py::arg("config"), py::arg("base_dir") = py::none(), "A bending config read and checked whole.");

  m.def("compress", [](const py::object& specimens, const py::object& model, const py::object& protocol,
                       const py::object& progress) {
    const std::vector<Specimen> s = specimens_argument(specimens);
    const ModelSpec mod = model_argument(model);
    const CompressionProtocol p = compression_argument(protocol);
    check_punch_speed(p.root, s, mod, p.spec);
    return run_released(s, progress, [&](Progress& pr) { return run_compression_ensemble(s, mod, p.spec, pr); });
  }, py::arg("specimens"), py::arg("model") = py::none(), py::arg("protocol") = py::none(),
     py::arg("progress") = py::none(),
     "Load/unload compression of each specimen, as `aerobpm compress` runs it (the GIL released); "
     "progress(task, fraction, status) is called from the running threads with the GIL held.");
  m.def("bend", [](const py::object& specimens, const py::object& model, const py::object& protocol,
                   const py::object& progress) {
    const std::vector<Specimen> s = specimens_argument(specimens);
    const ModelSpec mod = model_argument(model);
    const BendingProtocol p = py::isinstance<BendingProtocol>(protocol)
                                  ? protocol.cast<BendingProtocol>()
                                  : read_protocol<BendingSpec>(protocol, py::none(), "bending", read_bending_spec);
    check_punch_speed(p.root, s, mod, p.spec);
    return run_released(s, progress, [&](Progress& pr) { return run_bending_ensemble(s, mod, p.spec, pr); });
  }, py::arg("specimens"), py::arg("model") = py::none(), py::arg("protocol") = py::none(),
     py::arg("progress") = py::none(), "Three-point bending of each specimen, as `aerobpm bend` runs it.");
}

}  // namespace aerobpm::python
