// Specimens: generated from a config, loaded from a file, imported from CSV or LAMMPS data. Their particles and
// bonds are NumPy views of the C++ arrays (read-only; .copy() to change them), their statistics a dict.
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "python/bindings.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"
#include "specimen/specimen_import.hpp"
#include "specimen/specimen_io.hpp"

namespace aerobpm::python {

namespace {

using SpecimenPtr = std::shared_ptr<Specimen>;

py::dict stats_dict(const SpecimenStats& stats) {
  py::dict d;
  visit_stats(stats, [&](const char* name, const auto& v) { d[name] = v; });
  return d;
}

py::array_t<std::int64_t> coordination(const Specimen& s) {
  py::array_t<std::int64_t> out(py::ssize_t(s.particles.size()));
  std::fill_n(out.mutable_data(), out.size(), 0);
  std::int64_t* c = out.mutable_data();
  for (std::size_t k = 0; k < s.bonds.size(); ++k) ++c[s.bonds.first[k]], ++c[s.bonds.second[k]];
  return out;
}

void warn_all(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) < 0) throw py::error_already_set();
}

SpecimenPtr run_generate(const py::object& config, const py::object& seed, const py::object& base_dir) {
  Document doc = read_document(config, base_dir);
  // A file's text is stored verbatim, as the command line stores it; a dict's as the TOML it stands for.
  std::string text;
  GeneratorSpec spec = doc.from_file ? load_generator_spec(doc.path, &text) : read_generator_document(doc.root);
  if (!doc.from_file) text = doc.root.text();
  if (!seed.is_none())
    spec.seed = std::uint64_t(option_integer(declared(top_level_params(), "seed"), py::str(seed).cast<std::string>(),
                                             "seed"));
  auto s = std::make_shared<Specimen>();
  {
    py::gil_scoped_release release;
    *s = generate(spec);
  }
  s->config_text = text;
  return s;
}

ImportOptions import_options(double length_unit, double density_unit, double overlap_tolerance, std::string atom_style,
                             bool bonds_by_distance) {
  ImportOptions o;
  const auto checked = [](const char* key, double v, const char* name) {
    return option_value(declared(import_option_params(), key), v, name);
  };
  o.length_unit = checked("length_unit_m", length_unit, "length_unit");
  o.density_unit = checked("density_unit_kg_m3", density_unit, "density_unit");
  o.overlap_tolerance = checked("overlap_tolerance", overlap_tolerance, "overlap_tolerance");
  o.atom_style = std::move(atom_style);
  o.bonds_by_distance = bonds_by_distance;
  return o;
}

// The specimen config of an import: a file, or a dict read as one.
struct ImportConfig {
  GeneratorSpec spec;
  std::string text, name;
};
ImportConfig import_config(const py::object& config, const py::object& base_dir) {
  Document doc = read_document(config, base_dir);
  ImportConfig c;
  c.name = doc.path;
  c.spec = doc.from_file ? load_generator_spec(doc.path, &c.text) : read_generator_document(doc.root);
  if (!doc.from_file) c.text = doc.root.text();
  return c;
}

SpecimenPtr imported(ImportResult r) {
  warn_all(r.warnings);
  return std::make_shared<Specimen>(std::move(r.specimen));
}

}  // namespace

void bind_specimens(py::module_& m) {
  py::class_<Specimen, SpecimenPtr>(m, "Specimen",
                                    "A bonded-particle specimen. Arrays in SI units (m, kg), views of the C++ "
                                    "memory: read-only, valid as long as the specimen is referenced.")
      .def_property_readonly("positions", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.particles.position; }),
                             "particle centres, (N, 3) float64, m")
      .def_property_readonly("radii", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.particles.radius; }),
                             "particle radii, (N,) float64, m")
      .def_property_readonly("masses", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.particles.mass; }),
                             "particle masses, (N,) float64, kg")
      .def_property_readonly("bonds", [](const Specimen& s) { return pairs_array(s.bonds.first, s.bonds.second); },
                             "the particles each bond joins, (M, 2) uint32, first < second (a copy)")
      .def_property_readonly("bond_radii", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.bonds.radius; }),
                             "bond radii, (M,) float64, m")
      .def_property_readonly("bond_lengths0", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.bonds.length0; }),
                             "bond lengths at creation, (M,) float64, m")
      .def_property_readonly("bond_status", array_getter<Specimen>([](const Specimen& s) -> auto& { return s.bonds.status; }),
                             "(M,) uint8: 0 intact, 1 collapsed, 2 broken")
      .def_property_readonly("coordination", &coordination, "bonds per particle, (N,) int64")
      .def_property_readonly("stats", [](const Specimen& s) { return stats_dict(s.stats); },
                             "the generator's statistics (names with their SI units), as `generate` prints them")
      .def_property_readonly("seed", [](const Specimen& s) { return s.spec.seed; })
      .def_property_readonly("version", [](const Specimen& s) { return s.version; })
      .def_property_readonly("config_text", [](const Specimen& s) { return s.config_text; })
      .def("__len__", [](const Specimen& s) { return s.particles.size(); })
      .def("save", [](const Specimen& s, const py::object& path) {
        const std::string p = path_string(path);
        py::gil_scoped_release release;
        save_specimen(p, s);
      }, py::arg("path"), "write the HDF5 file (and the XDMF beside it) as `aerobpm generate -o` does")
      .def("__repr__", [](const Specimen& s) {
        return "<aerobpm.Specimen: " + std::to_string(s.particles.size()) + " particles, " +
               std::to_string(s.bonds.size()) + " bonds, seed " + std::to_string(s.spec.seed) + ">";
      });

  m.def("generate", &run_generate, py::arg("config"), py::arg("seed") = py::none(), py::arg("base_dir") = py::none(),
        "Generate a specimen from a specimen config (TOML path or dict, the keys of `aerobpm generate --keys`); "
        "seed overrides the config's.");
  m.def("load_specimen", [](const py::object& path) {
    const std::string p = path_string(path);
    py::gil_scoped_release release;
    return std::make_shared<Specimen>(load_specimen(p));
  }, py::arg("path"), "Load a specimen file written by `aerobpm generate` or `import` (or Specimen.save).");
  m.def("import_csv", [](const py::object& particles, const py::object& bonds, const py::object& config,
                         double length_unit, double overlap_tolerance, bool bonds_by_distance, const py::object& base_dir) {
    const ImportOptions o = import_options(length_unit, 1.0, overlap_tolerance, "", bonds_by_distance);
    const ImportConfig c = import_config(config, base_dir);
    const std::string p = path_string(particles), b = bonds.is_none() ? "" : path_string(bonds);
    std::optional<ImportResult> r;
    {
      py::gil_scoped_release release;
      r = import_csv_specimen(p, b, c.spec, c.text, c.name, o);
    }
    return imported(std::move(*r));
  }, py::arg("particles"), py::arg("bonds") = py::none(), py::kw_only(), py::arg("config"),
     py::arg("length_unit") = ImportOptions{}.length_unit,
     py::arg("overlap_tolerance") = ImportOptions{}.overlap_tolerance, py::arg("bonds_by_distance") = false,
     py::arg("base_dir") = py::none(),
     "A specimen from CSV files (particles: id,x,y,z,radius; bonds: id1,id2[,radius,length0]) with the material "
     "of a specimen config, checked as `aerobpm import --csv` checks them; its warnings as UserWarning.");
  m.def("import_lammps", [](const py::object& data, const py::object& config, double length_unit, double density_unit,
                            double overlap_tolerance, const std::string& atom_style, bool bonds_by_distance,
                            const py::object& base_dir) {
    const ImportOptions o = import_options(length_unit, density_unit, overlap_tolerance, atom_style, bonds_by_distance);
    const ImportConfig c = import_config(config, base_dir);
    const std::string p = path_string(data);
    std::optional<ImportResult> r;
    {
      py::gil_scoped_release release;
      r = import_lammps_specimen(p, c.spec, c.text, c.name, o);
    }
    return imported(std::move(*r));
  }, py::arg("data"), py::kw_only(), py::arg("config"), py::arg("length_unit") = ImportOptions{}.length_unit,
     py::arg("density_unit") = ImportOptions{}.density_unit,
     py::arg("overlap_tolerance") = ImportOptions{}.overlap_tolerance, py::arg("atom_style") = "", py::arg("bonds_by_distance") = false,
     py::arg("base_dir") = py::none(),
     "A specimen from a LAMMPS data file, checked as `aerobpm import --lammps` checks it.");
}

}  // namespace aerobpm::python
