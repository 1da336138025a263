#pragma once
// TOML -> GeneratorSpec. Every key is declared once below (ParamSpec: key with its unit, default, range, meaning);
// the --help text and the key table of docs/specimen.md are generated from the same declarations.
//
//   seed = 1                       # std::mt19937_64 seed of the random placement
//   [cylinder]  diameter_mm, length_mm, orientation = "vertical" | "horizontal"
//   [particles] radius_um, packing_fraction (or count), packing_fraction_initial
//   [bonds]     radius_um, distance_um
//   [packing]   overlap_tolerance, max_iterations, relaxation, momentum
//   [coarse_graining] target_particles or scale       (absent: full scale)
//   [material]  particle_density_kg_m3, particle_youngs_modulus_MPa, ...
//
// Lengths are given at full scale; [coarse_graining] multiplies them by s (see coarse_grain()).
#include <span>
#include <string>

#include "kernel/io/config.hpp"
#include "kernel/params.hpp"
#include "kernel/specimen/specimen.hpp"

namespace aerobpm {

std::span<const ParamSpec> cylinder_params();
std::span<const ParamSpec> particle_params();
std::span<const ParamSpec> bond_params();
std::span<const ParamSpec> packing_params();
std::span<const ParamSpec> coarse_graining_params();
std::span<const ParamSpec> material_params();

// Reads the specimen keys of table t (the root of a specimen file, or a [specimen] table of a larger config).
// Does not call finish(): the caller decides when all keys of the document have been read.
GeneratorSpec read_generator_spec(const ConfigTable& t);
SpecimenMaterial read_material(const ConfigTable& t);

// Loads a specimen config file, reads it and refuses unknown keys. config_text (if given) receives the file's
// TOML, to be stored with the specimen.
GeneratorSpec load_generator_spec(const std::string& path, std::string* config_text = nullptr);

// The same for TOML text (source_name appears in the error messages).
GeneratorSpec parse_generator_spec(const std::string& text, const std::string& source_name);

// Markdown description of every key (for --help and docs/specimen.md).
std::string describe_specimen_config();

}  // namespace aerobpm
