#pragma once
// The material model of a run: bond law and its parameters, moduli, contact law, effects and solver settings,
// applied to a specimen to make a scene. Read from the [model] and [solver] tables of a config.
#include <string>

#include "io/config.hpp"
#include "kernel/scene.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The material: what a model file (fitted.toml) carries and replaces in an experiment's model (model_file.hpp).
struct ModelMaterial {
  BondLaw bond_law;                      // default: the paper's aerogel law with the paper's values
  // The moduli, density and Poisson ratio default to a generated specimen's (SpecimenMaterial).
  double bond_youngs = SpecimenMaterial{}.bond_youngs;  // Pa, E_b (calibration step 1 scales it)
  double particle_youngs_ratio = 1.0;    // particle E = ratio * E_b: the two are scaled together
  double poisson = SpecimenMaterial{}.bond_poisson;  // bonds and particles (Table 1)
  double particle_density = SpecimenMaterial{}.particle_density;
  ContactLaw contact;
};

// The material and the settings of the scene it runs in, which stay the experiment's.
struct ModelSpec : ModelMaterial {
  Effects effects = quasi_static_effects();
  double break_strain = 0.05;            // tensile break strain, used when effects.tensile_breakage
  SolverSettings solver;

  static Effects quasi_static_effects();
  double particle_youngs() const { return particle_youngs_ratio * bond_youngs; }
  SpecimenMaterial material() const;
  // The same model with bond and particle moduli multiplied by lambda.
  ModelSpec scaled(double lambda) const;
};

// The declared keys of [model]: the material (what a model file carries) and the scene's settings (the bond
// law's, [model.contact], [model.effects] and [solver] are declared with their structs).
Fields<ModelSpec> model_material_params();
Fields<ModelSpec> model_scene_params();

// Reads [model] (bond_law, moduli, [model.<law name>] parameters, [model.contact], [model.effects]) and [solver].
ModelSpec read_model(const ConfigTable& root);
// The keys these tables accept, as Markdown (for --help and docs).
std::string describe_model_keys();

// The specimen's particles and bonds with this model's materials, laws, effects and solver settings; no walls.
Scene make_scene(const Specimen& specimen, const ModelSpec& model);

}  // namespace aerobpm
