#include "kernel/specimen/specimen_config.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "kernel/specimen/generator.hpp"

namespace aerobpm {

namespace {

constexpr double um = 1e-6, mm = 1e-3, MPa = 1e6;

constexpr std::array kCylinder{
    ParamSpec{"diameter_mm", mm, 12.2, 0.01, 1e4, "diameter of the specimen cylinder"},
    ParamSpec{"length_mm", mm, 27.8, 0.01, 1e4, "length of the cylinder along its axis"},
};
constexpr std::array kParticles{
    ParamSpec{"radius_um", um, 152.5, 0.01, 1e6, "particle radius after the shrink, at full scale"},
    ParamSpec{"packing_fraction", 1.0, 0.4525, 1e-4, kDensestPacking,
              "solid fraction of the cylinder after the shrink; sets the particle count (99,000 at full scale)"},
    ParamSpec{"count", 1.0, 0.0, 2.0, 4e9,
              "particle count (integer), instead of packing_fraction; not with [coarse_graining]"},
    ParamSpec{"packing_fraction_initial", 1.0, 0.58, 1e-3, kRandomPackingLimit,
              "packing fraction of the inflated spheres in the force-biased stage (random packings jam near "
              "0.64; no packing exceeds pi/sqrt(18) = 0.7405)"},
};
constexpr std::array kBonds{
    ParamSpec{"radius_um", um, 122.5, 0.01, 1e6, "bond radius at full scale (a bond gets min(r_b, r_i, r_j))"},
    ParamSpec{"distance_um", um, 366.5, 0.01, 1e6,
              "centre-distance threshold at full scale: every closer pair is bonded"},
};
constexpr std::array kPacking{
    ParamSpec{"overlap_tolerance", 1.0, 1e-3, 1e-9, 0.5,
              "stop when every overlap is below this fraction of the inflated radius"},
    ParamSpec{"max_iterations", 1.0, 20000, 1, 1e9, "give up (error) after this many sweeps (integer)"},
    ParamSpec{"relaxation", 1.0, 1.0, 1e-3, 1.0, "fraction of the summed half-overlaps a particle moves per sweep"},
    ParamSpec{"momentum", 1.0, 0.9, 0.0, 0.99, "fraction of its previous move a particle repeats (heavy ball)"},
};
constexpr std::array kCoarseGraining{
    ParamSpec{"target_particles", 1.0, 0.0, 2.0, 4e9,
              "about this many particles: s = (N_full / target)^(1/3) (absent: full scale)"},
    ParamSpec{"scale", 1.0, 1.0, 1e-3, 1e3, "the factor s itself, instead of target_particles"},
};
constexpr std::array kMaterial{
    ParamSpec{"particle_density_kg_m3", 1.0, 147.0, 1e-3, 1e5,
              "particle density (aerogel density / packing fraction: 66.5 / 0.4525)"},
    ParamSpec{"particle_youngs_modulus_MPa", MPa, 100.0, 1e-6, 1e6, "particle Young's modulus (Hertz contacts)"},
    ParamSpec{"particle_poisson_ratio", 1.0, 0.2, -0.99, 0.49, "particle Poisson ratio"},
    ParamSpec{"bond_youngs_modulus_MPa", MPa, 100.0, 1e-6, 1e6, "bond Young's modulus"},
    ParamSpec{"bond_poisson_ratio", 1.0, 0.2, -0.99, 0.49, "bond Poisson ratio"},
};

// An integer key declared as a ParamSpec: read as an integer, range-checked in the file's terms.
long integer_param(const ConfigTable& t, const ParamSpec& spec) {
  const long v = t.integer(spec.key, static_cast<long>(spec.default_value));
  if (!(static_cast<double>(v) >= spec.min && static_cast<double>(v) <= spec.max))
    t.fail(spec.key, fmt::format("value {} is outside the valid range [{}, {}] ({})", v, spec.min, spec.max,
                                 spec.meaning));
  return v;
}

void read_cylinder(const ConfigTable& t, CylinderShape& c) {
  c.radius = 0.5 * t.param(kCylinder[0]);
  c.length = t.param(kCylinder[1]);
  const std::string o = t.string("orientation", "vertical");
  if (o != "vertical" && o != "horizontal")
    t.fail("orientation", fmt::format("\"{}\" is not an orientation; expected \"vertical\" (axis along z, "
                                      "compression) or \"horizontal\" (axis along x, bending)",
                                      o));
  c.horizontal = o == "horizontal";
}

void read_particles(const ConfigTable& t, GeneratorSpec& s) {
  s.particle_radius = t.param(kParticles[0]);
  if (t.has("count") && t.has("packing_fraction"))
    t.fail("count", "give either count or packing_fraction, not both");
  s.packing_fraction = t.param(kParticles[1]);
  if (t.has("count")) s.particle_count = static_cast<std::size_t>(integer_param(t, kParticles[2]));
  s.packing_fraction_initial = t.param(kParticles[3]);
}

void read_packing(const ConfigTable& t, GeneratorSpec& s) {
  s.overlap_tolerance = t.param(kPacking[0]);
  s.max_iterations = static_cast<int>(integer_param(t, kPacking[1]));
  s.relaxation = t.param(kPacking[2]);
  s.momentum = t.param(kPacking[3]);
}

std::uint64_t read_seed(const ConfigTable& t) {
  const long seed = t.integer("seed", 1);
  if (seed < 0) t.fail("seed", fmt::format("value {} must be a non-negative integer", seed));
  return static_cast<std::uint64_t>(seed);
}

// Applies [coarse_graining] to the full-scale spec s; the table's location is used for error messages.
GeneratorSpec apply_coarse_graining(const ConfigTable& root, const ConfigTable& cg, const GeneratorSpec& s) {
  const bool by_target = cg.has("target_particles"), by_scale = cg.has("scale");
  if (!by_target && !by_scale) return s;
  if (by_target && by_scale) cg.fail("scale", "give either target_particles or scale, not both");
  if (s.particle_count > 0)
    root.table("particles").fail("count", "count and [coarse_graining] both set the particle number; keep one");
  try {
    if (by_target) return coarse_grain(s, static_cast<double>(integer_param(cg, kCoarseGraining[0])));
    return coarse_grain_by_factor(s, cg.param(kCoarseGraining[1]));
  } catch (const std::invalid_argument& e) {
    cg.fail(by_target ? "target_particles" : "scale", e.what());
  }
}

std::string section(std::string_view table, std::span<const ParamSpec> specs) {
  return fmt::format("`[{}]`\n\n{}\n", table, describe(specs));
}

}  // namespace

std::span<const ParamSpec> cylinder_params() { return kCylinder; }
std::span<const ParamSpec> particle_params() { return kParticles; }
std::span<const ParamSpec> bond_params() { return kBonds; }
std::span<const ParamSpec> packing_params() { return kPacking; }
std::span<const ParamSpec> coarse_graining_params() { return kCoarseGraining; }
std::span<const ParamSpec> material_params() { return kMaterial; }

SpecimenMaterial read_material(const ConfigTable& t) {
  SpecimenMaterial m;
  m.particle_density = t.param(kMaterial[0]);
  m.particle_youngs = t.param(kMaterial[1]);
  m.particle_poisson = t.param(kMaterial[2]);
  m.bond_youngs = t.param(kMaterial[3]);
  m.bond_poisson = t.param(kMaterial[4]);
  return m;
}

GeneratorSpec read_generator_spec(const ConfigTable& t) {
  GeneratorSpec s;
  t.string("description", "");  // free text, kept only in the recorded config
  s.seed = read_seed(t);
  read_cylinder(t.table("cylinder"), s.shape);
  read_particles(t.table("particles"), s);
  const ConfigTable bonds = t.table("bonds");
  s.bond_radius = bonds.param(kBonds[0]);
  s.bond_distance = bonds.param(kBonds[1]);
  read_packing(t.table("packing"), s);
  s.material = read_material(t.table("material"));
  return apply_coarse_graining(t, t.table("coarse_graining"), s);
}

GeneratorSpec parse_generator_spec(const std::string& text, const std::string& source_name) {
  const ConfigTable root = ConfigTable::parse(text, source_name);
  const GeneratorSpec spec = read_generator_spec(root);
  root.finish();
  try {
    validate(spec);  // the combination of keys (each one is already range-checked)
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", source_name, e.what()));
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
  std::string out =
      "- Top level: `seed` (integer >= 0, default 1: seed of std::mt19937_64 for the random placement; "
      "`aerobpm generate --seed` overrides it) and `description` (free text).\n"
      "- `[cylinder]` also takes `orientation` = \"vertical\" (default: axis along z, compression) or "
      "\"horizontal\" (axis along x, bending).\n"
      "- Lengths are full-scale values; `[coarse_graining]` multiplies particle radius, bond radius and bond "
      "distance by s.\n"
      "- `count`, `target_particles` and `scale` have no default: absent means \"use packing_fraction\" and "
      "\"full scale\".\n\n";
  out += section("cylinder", kCylinder);
  out += section("particles", kParticles);
  out += section("bonds", kBonds);
  out += section("packing", kPacking);
  out += section("coarse_graining", kCoarseGraining);
  out += section("material", kMaterial);
  return out;
}

}  // namespace aerobpm
