#include "experiments/compression_config.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <limits>

namespace aerobpm {

namespace {
constexpr std::array<Field<CompressionSpec>, 12> kProtocol{{
    {{"max_strain", 1.0, 1e-4, 0.95, "strain at which the punch turns back (paper: 0.4)"},
     &CompressionSpec::max_strain},
    {{"punch_speed_mm_s", units::mm_per_s, 1e-6, 1e6,
      "punch speed (default from the convergence study in docs/compression.md)"},
     &CompressionSpec::punch_speed},
    {{"strain_spacing", 1.0, 1e-6, 0.1, "strain grid of the recorded curve"}, &CompressionSpec::strain_spacing},
    {{"release_strain", 1.0, 0.0, 0.5, "unloading ends once the punch force has been zero over this much strain"},
     &CompressionSpec::release_strain},
    {{"energy_every", 1.0, 1e-5, 0.5, "strain between kinetic / elastic energy samples"},
     &CompressionSpec::energy_every},
    {{"ramp_strain", 1.0, 0.0, 0.5,
      "each branch starts from rest: the speed rises over this strain (0: full speed from the first step)"},
     &CompressionSpec::ramp_strain},
    {{"slow_strain", 1.0, 0.0, 1.0, "the loading runs slower over its first slow_strain"},
     &CompressionSpec::slow_strain},
    {{"slow_unload_strain", 1.0, 0.0, 1.0, "the unloading runs slower over its first slow_unload_strain"},
     &CompressionSpec::slow_unload_strain},
    {{"slow_speed_ratio", 1.0, 1e-3, 1.0, "speed over slow_strain, as a fraction of the punch speed"},
     &CompressionSpec::slow_speed_ratio},
    {{"slow_min_speed_mm_s", units::mm_per_s, 0.0, 1e6,
      "the slow start never runs slower than this (nor faster than the punch): 0 for slow_speed_ratio alone"},
     &CompressionSpec::slow_min_speed},
    {{"slow_transition_strain", 1.0, 0.0, 1.0, "after slow_strain the speed rises to the full one over this"},
     &CompressionSpec::slow_transition_strain},
    {flag("unload", "after max_strain the punch moves back up (the unloading branch)"), &CompressionSpec::unload},
}};
constexpr SupportKeys kPlatform{
    wall_youngs_key("platform_youngs_modulus_GPa", "Young's modulus of the platform (default steel)"),
    wall_poisson_key("platform_poisson_ratio", "Poisson ratio of the platform (default steel)")};
constexpr std::array<Field<CompressionSpec>, 2> kAfterWalls{{
    {flag("particle_cross_section",
          "stress over the packing's own cross-section (largest sphere-surface distance from its axis) instead of "
          "the specimen config's cylinder"),
     &CompressionSpec::particle_cross_section},
    {max_steps_key(), &CompressionSpec::max_steps},
}};
constexpr auto kCompression = joined(kProtocol, wall_material_fields<CompressionSpec>(kPlatform), kAfterWalls);
}  // namespace

Fields<CompressionSpec> compression_params() { return kCompression; }

CompressionSpec read_compression_spec(const ConfigTable& root) {
  CompressionSpec s;
  const ConfigTable t = root.table("compression");
  t.read(kCompression, s);
  check_wall_materials(t, s, kPlatform);
  // A modulus needs a few points below 4 % strain and a curve a few points per branch: a grid as coarse as the
  // test itself would put a point past the turning strain.
  if (s.strain_spacing * kMinGridPoints > s.max_strain)
    t.fail("strain_spacing",
           fmt::format("{} gives fewer than {:.0f} points up to max_strain = {}: at most {:.3g}", s.strain_spacing,
                       kMinGridPoints, s.max_strain, s.max_strain / kMinGridPoints));
  return s;
}

void check_punch_speed(const ConfigTable& root, const std::vector<Specimen>& specimens, const ModelSpec& model,
                       const CompressionSpec& spec, std::string_view option) {
  check_run_length(
      root, "compression", specimens, [&](const Specimen& s) { return estimated_steps(s, model, spec); },
      spec.punch_speed, spec.max_steps, option);
  double fewest = std::numeric_limits<double>::infinity();
  for (const Specimen& specimen : specimens) fewest = std::min(fewest, steps_per_grid_interval(specimen, model, spec));
  if (fewest >= kQuasiStaticStepsPerGridInterval) return;
  const std::string problem = punch_speed_problem(fewest, spec);
  if (fewest >= kMinStepsPerGridInterval) {
    spdlog::warn("{}: {}", option.empty() ? root.table("compression").where("punch_speed_mm_s") : std::string(option),
                 problem);
    return;
  }
  if (!option.empty()) throw std::invalid_argument(fmt::format("{}: {}", option, problem));
  root.table("compression").fail("punch_speed_mm_s", problem);
}

}  // namespace aerobpm
