#pragma once
// Model files: the [model] table of a calibrated model (fitted.toml) written and read back side by side, and the
// rule of what such a file replaces in an experiment's own model.
#include <string>

#include "experiments/model.hpp"

namespace aerobpm {

// The [model] table of a model as TOML text; read back by read_model it gives the same doubles bit for bit.
std::string model_toml(const ModelSpec& m);

// The material a model file describes (ModelMaterial: bond law and its parameters, moduli, Poisson ratio, density
// and contact law) replaces the experiment's. The experiment keeps the rest of its ModelSpec (effects, break
// strain, solver settings), which belongs to the scene, not to the material. The file must have a [model] table
// and no unknown keys in it.
ModelSpec with_model_file(const ModelSpec& experiment, const std::string& model_file);

}  // namespace aerobpm
