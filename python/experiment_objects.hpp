#pragma once
// The Python objects of the experiments that the calibration bindings use too: a model, a compression protocol
// (with the config it was read from, which error messages name), and the conversions of their arguments.
#include <memory>
#include <vector>

#include "experiments/compression.hpp"
#include "experiments/model.hpp"
#include "python/bindings.hpp"

namespace aerobpm::python {

// A [compression] or [bending] table read, with the document it came from (check_punch_speed names its keys).
template <class Spec>
struct Protocol {
  Spec spec;
  ConfigTable root;
};
using CompressionProtocol = Protocol<CompressionSpec>;

// A model, a protocol or the specimens as passed: the object itself, or a config (path or dict) to read it from.
ModelSpec model_argument(const py::object& model);
CompressionProtocol compression_argument(const py::object& protocol);
std::vector<Specimen> specimens_argument(const py::object& specimens);

// The law parameters of a model by their keys (eps_y, beta, alpha for the aerogel law), in SI units; params is a
// dict, or a sequence in the order of `names` (default: every parameter of the law, in its order).
ModelSpec with_params(ModelSpec m, const py::object& params, const py::object& names);

// The listener of a progress callback(task, fraction, status): called with the GIL held.
Progress::Listener progress_listener(const py::object& callback);

}  // namespace aerobpm::python
