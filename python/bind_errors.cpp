// The module's exceptions: one Python class per kind of C++ error, all under aerobpm.Error, each with the message
// the command line prints for it.
#include <exception>
#include <new>
#include <stdexcept>

#include "io/config.hpp"
#include "io/input_error.hpp"
#include "kernel/simulation.hpp"
#include "python/bindings.hpp"

namespace aerobpm::python {

namespace {
py::handle new_exception(py::module_& m, const char* name, py::handle bases, const char* doc) {
  const std::string qualified = std::string("aerobpm.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps the reference
  return type;
}
}  // namespace

void bind_errors(py::module_& m) {
  static py::handle error =
      new_exception(m, "Error", PyExc_Exception, "Any error of aerobpm; its message is the command line's.");
  static py::handle config = new_exception(m, "ConfigError", error,
                                           "A config (TOML file or dict) with an unknown key, a value of the wrong "
                                           "type or outside its range: the message names the file, table and key.");
  static py::handle input = new_exception(m, "InputFileError", error,
                                          "An input file that cannot be read or whose content is wrong (specimen, "
                                          "result, curve, CSV, LAMMPS data, calibration log): the message names "
                                          "the file and the line, dataset or attribute.");
  static py::handle simulation = new_exception(m, "SimulationError", error,
                                               "A run that became unstable: the message names the step, the time "
                                               "and the particle or bond.");
  static py::handle argument =
      new_exception(m, "ArgumentError", py::make_tuple(error, py::handle(PyExc_ValueError)),
                    "An argument, or a combination of settings, outside its valid range.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ValueError, ...) are translated by pybind11
    } catch (const ConfigError& e) {
      PyErr_SetString(config.ptr(), e.what());
    } catch (const InputFileError& e) {
      PyErr_SetString(input.ptr(), e.what());
    } catch (const SimulationError& e) {
      PyErr_SetString(simulation.ptr(), e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(argument.ptr(), e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
}

}  // namespace aerobpm::python
