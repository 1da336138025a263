#pragma once
// TOML -> GeneratorSpec. Every key is declared once in specimen_config.cpp (Field: key with its unit, range,
// meaning, bound to the member it fills; the default is the member's); the --help text and the key table of
// docs/specimen.md are generated from the same declarations.
//
//   seed                           # std::mt19937_64 seed of the random placement
//   [cylinder]  diameter_mm, length_mm, orientation = "vertical" | "horizontal"
//   [particles] radius_um, packing_fraction (or count), packing_fraction_initial
//   [bonds]     radius_um, distance_um
//   [packing]   overlap_tolerance, max_iterations, relaxation, momentum
//   [coarse_graining] target_particles or scale       (absent: full scale)
//   [material]  particle_density_kg_m3, particle_youngs_modulus_MPa, ...
//
// Lengths are given at full scale; [coarse_graining] multiplies them by s (see coarse_grain()).
#include <string>

#include "io/config.hpp"
#include "kernel/params.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The keys the specimen's [material] table shares with the model's [model] table.
inline constexpr ParamSpec kParticleDensityKey{"particle_density_kg_m3", 1.0, 1e-3, 1e5,
                                               "density of the primary particles (aerogel density / packing "
                                               "fraction: 66.5 / 0.4525)"};
inline constexpr ParamSpec kBondYoungsKey{"bond_youngs_modulus_MPa", units::MPa, 1e-6, 1e6,
                                          "Young's modulus E_b of the bonds"};

// The [coarse_graining] keys: how to choose the factor s that coarse_grain() applies to the full-scale spec.
struct CoarseGraining {
  std::size_t target_particles = 0;
  double scale = 1.0;
};

// The declared keys of each table.
Fields<GeneratorSpec> top_level_params();
Fields<CylinderShape> cylinder_params();
Fields<GeneratorSpec> particle_params();
Fields<GeneratorSpec> bond_params();
Fields<GeneratorSpec> packing_params();
Fields<CoarseGraining> coarse_graining_params();
Fields<SpecimenMaterial> material_params();

// Reads the specimen keys of table t (the root of a specimen file, or a [specimen] table of a larger config).
// Does not call finish(): the caller decides when all keys of the document have been read.
GeneratorSpec read_generator_spec(const ConfigTable& t);
SpecimenMaterial read_material(const ConfigTable& t);

// Loads a specimen config file, reads it and refuses unknown keys. config_text (if given) receives the file's
// TOML, to be stored with the specimen.
GeneratorSpec load_generator_spec(const std::string& path, std::string* config_text = nullptr);

// The same for TOML text (source_name appears in the error messages).
GeneratorSpec parse_generator_spec(const std::string& text, const std::string& source_name);
// The same for a whole document already in memory (the Python module's dicts).
GeneratorSpec read_generator_document(const ConfigTable& root);

// Markdown description of every key (for --help and docs/specimen.md).
std::string describe_specimen_config();

}  // namespace aerobpm
