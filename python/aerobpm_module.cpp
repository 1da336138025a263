// The Python module `aerobpm` (docs/python.md): the toolkit from a script or a notebook.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "python/bindings.hpp"

PYBIND11_MODULE(aerobpm, m) {
  using namespace aerobpm::python;
  m.doc() = "aerobpm: bonded-particle model of biopolymer aerogels - specimens, virtual experiments, calibration "
            "and prediction (docs/python.md)";
  m.attr("__version__") = AEROBPM_VERSION;
  // The libraries log through spdlog as the command line does, here all to stderr (stdout is the script's); a
  // script sees warnings and errors by default.
  spdlog::set_default_logger(spdlog::stderr_color_mt("aerobpm"));
  spdlog::set_level(spdlog::level::warn);
  m.def("set_log_level", [](const std::string& level) {
    const spdlog::level::level_enum l = spdlog::level::from_str(level);
    if (l == spdlog::level::off && level != "off")
      throw std::invalid_argument("set_log_level: '" + level + "' is none of trace, debug, info, warn, error, off");
    spdlog::set_level(l);
  }, py::arg("level"), "The level of the libraries' log lines on stderr: info shows what the commands print.");
  bind_errors(m);
  bind_specimens(m);
  bind_experiments(m);
  bind_calibration(m);
}
