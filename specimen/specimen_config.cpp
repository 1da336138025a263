#include "specimen/specimen_config.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "specimen/generator.hpp"

namespace aerobpm {

namespace {

using units::mm, units::um, units::MPa;

constexpr std::array<Field<GeneratorSpec>, 1> kTopLevel{{
    {{"seed", 1.0, 0.0, static_cast<double>(std::numeric_limits<std::int64_t>::max()),
      "seed of std::mt19937_64 for the random placement (integer; `aerobpm generate --seed` overrides it)"},
     &GeneratorSpec::seed},
}};
constexpr std::array<Field<CylinderShape>, 2> kCylinder{{
    {{"diameter_mm", mm, 0.01, 1e4, "diameter of the specimen cylinder"}, &CylinderShape::diameter},
    {{"length_mm", mm, 0.01, 1e4, "length of the cylinder along its axis"}, &CylinderShape::length},
}};
constexpr std::array<Field<GeneratorSpec>, 4> kParticles{{
    {{"radius_um", um, 0.01, 1e6, "particle radius after the shrink, at full scale"}, &GeneratorSpec::particle_radius},
    {{"packing_fraction", 1.0, 1e-4, kDensestPacking,
      "solid fraction of the cylinder after the shrink; sets the particle count (99,000 at full scale)"},
     &GeneratorSpec::packing_fraction},
    {{"count", 1.0, 2.0, 4e9, "particle count (integer), instead of packing_fraction; not with [coarse_graining]",
      "from packing_fraction"},
     &GeneratorSpec::particle_count},
    {{"packing_fraction_initial", 1.0, 1e-3, kRandomPackingLimit,
      "packing fraction of the inflated spheres in the force-biased stage (random packings jam near 0.64; no "
      "packing exceeds pi/sqrt(18) = 0.7405)"},
     &GeneratorSpec::packing_fraction_initial},
}};
constexpr std::array<Field<GeneratorSpec>, 2> kBonds{{
    {{"radius_um", um, 0.01, 1e6, "bond radius at full scale (a bond gets min(r_b, r_i, r_j))"},
     &GeneratorSpec::bond_radius},
    {{"distance_um", um, 0.01, 1e6, "centre-distance threshold at full scale: every closer pair is bonded"},
     &GeneratorSpec::bond_distance},
}};
constexpr std::array<Field<GeneratorSpec>, 4> kPacking{{
    {{"overlap_tolerance", 1.0, 1e-9, 0.5, "stop when every overlap is below this fraction of the inflated radius"},
     &GeneratorSpec::overlap_tolerance},
    {{"max_iterations", 1.0, 1, 1e9, "give up (error) after this many sweeps (integer)"},
     &GeneratorSpec::max_iterations},
    {{"relaxation", 1.0, 1e-3, 1.0, "fraction of the summed half-overlaps a particle moves per sweep"},
     &GeneratorSpec::relaxation},
    {{"momentum", 1.0, 0.0, 0.99, "fraction of its previous move a particle repeats (heavy ball)"},
     &GeneratorSpec::momentum},
}};

constexpr std::array<Field<CoarseGraining>, 2> kCoarseGraining{{
    {{"target_particles", 1.0, 2.0, 4e9, "about this many particles: s = (N_full / target)^(1/3)", "full scale"},
     &CoarseGraining::target_particles},
    {{"scale", 1.0, 1e-3, 1e3, "the factor s itself, instead of target_particles"}, &CoarseGraining::scale},
}};

constexpr std::array<Field<SpecimenMaterial>, 5> kMaterial{{
    {kParticleDensityKey, &SpecimenMaterial::particle_density},
    {{"particle_youngs_modulus_MPa", MPa, 1e-6, 1e6, "particle Young's modulus (Hertz contacts)"},
     &SpecimenMaterial::particle_youngs},
    {{"particle_poisson_ratio", 1.0, -0.99, 0.49, "particle Poisson ratio"}, &SpecimenMaterial::particle_poisson},
    {kBondYoungsKey, &SpecimenMaterial::bond_youngs},
    {{"bond_poisson_ratio", 1.0, -0.99, 0.49, "bond Poisson ratio"}, &SpecimenMaterial::bond_poisson},
}};

const char* orientation(const CylinderShape& c) { return c.horizontal ? "horizontal" : "vertical"; }

void read_cylinder(const ConfigTable& t, CylinderShape& c) {
  t.read(kCylinder, c);
  const std::string o = t.string("orientation", orientation(c));
  if (o != "vertical" && o != "horizontal")
    t.fail("orientation", fmt::format("\"{}\" is not an orientation; expected \"vertical\" (axis along z, "
                                      "compression) or \"horizontal\" (axis along x, bending)",
                                      o));
  c.horizontal = o == "horizontal";
}

void read_particles(const ConfigTable& t, GeneratorSpec& s) {
  if (t.has("count") && t.has("packing_fraction"))
    t.fail("count", "give either count or packing_fraction, not both");
  t.read(kParticles, s);
}

// Applies [coarse_graining] to the full-scale spec s; the table's location is used for error messages.
GeneratorSpec apply_coarse_graining(const ConfigTable& root, const ConfigTable& t, const GeneratorSpec& s) {
  const bool by_target = t.has("target_particles"), by_scale = t.has("scale");
  if (!by_target && !by_scale) return s;
  if (by_target && by_scale) t.fail("scale", "give either target_particles or scale, not both");
  if (s.particle_count > 0)
    root.table("particles").fail("count", "count and [coarse_graining] both set the particle number; keep one");
  CoarseGraining cg;
  t.read(kCoarseGraining, cg);
  try {
    const GeneratorSpec c =
        by_target ? coarse_grain(s, static_cast<double>(cg.target_particles)) : coarse_grain_by_factor(s, cg.scale);
    check_memory(c);
    return c;
  } catch (const std::invalid_argument& e) {
    t.fail(by_target ? "target_particles" : "scale", e.what());
  }
}

template <class T>
std::string section(std::string_view table, Fields<T> fields) {
  return fmt::format("`[{}]`\n\n{}\n", table, describe(fields));
}

}  // namespace

Fields<GeneratorSpec> top_level_params() { return kTopLevel; }
Fields<CylinderShape> cylinder_params() { return kCylinder; }
Fields<GeneratorSpec> particle_params() { return kParticles; }
Fields<GeneratorSpec> bond_params() { return kBonds; }
Fields<GeneratorSpec> packing_params() { return kPacking; }
Fields<CoarseGraining> coarse_graining_params() { return kCoarseGraining; }
Fields<SpecimenMaterial> material_params() { return kMaterial; }

SpecimenMaterial read_material(const ConfigTable& t) {
  SpecimenMaterial m;
  t.read(kMaterial, m);
  return m;
}

GeneratorSpec read_generator_spec(const ConfigTable& t) {
  GeneratorSpec s;
  t.string("description", "");  // free text, kept only in the recorded config
  t.read(kTopLevel, s);
  read_cylinder(t.table("cylinder"), s.shape);
  read_particles(t.table("particles"), s);
  t.table("bonds").read(kBonds, s);
  t.table("packing").read(kPacking, s);
  s.material = read_material(t.table("material"));
  return apply_coarse_graining(t, t.table("coarse_graining"), s);
}

GeneratorSpec parse_generator_spec(const std::string& text, const std::string& source_name) {
  return read_generator_document(ConfigTable::parse(text, source_name));
}

GeneratorSpec read_generator_document(const ConfigTable& root) {
  const GeneratorSpec spec = read_generator_spec(root);
  root.finish();
  try {
    validate(spec);  // the combination of keys (each one is already range-checked)
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", root.source(), e.what()));
  }
  return spec;
}

GeneratorSpec load_generator_spec(const std::string& path, std::string* config_text) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the specimen config", path));
  std::stringstream text;
  text << in.rdbuf();
  const GeneratorSpec spec = parse_generator_spec(text.str(), path);
  if (config_text) *config_text = text.str();  // verbatim, comments included, for the record
  return spec;
}

std::string describe_specimen_config() {
  std::string out = fmt::format(
      "- Top level: `description` (free text) and the keys of the table *Top level* below.\n"
      "- `[cylinder]` also takes `orientation` = \"vertical\" (axis along z, compression) or \"horizontal\" "
      "(axis along x, bending); default \"{}\".\n"
      "- Lengths are full-scale values; `[coarse_graining]` multiplies particle radius, bond radius and bond "
      "distance by s.\n\n",
      orientation(CylinderShape{}));
  out += fmt::format("Top level\n\n{}\n", describe(top_level_params()));
  out += section("cylinder", cylinder_params());
  out += section("particles", particle_params());
  out += section("bonds", bond_params());
  out += section("packing", packing_params());
  out += section("coarse_graining", coarse_graining_params());
  out += section("material", material_params());
  return out;
}

}  // namespace aerobpm
