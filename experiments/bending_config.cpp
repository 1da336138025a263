#include "experiments/bending_config.hpp"

#include <array>

namespace aerobpm {

namespace {
using units::mm;
constexpr std::array<Field<BendingSpec>, 8> kProtocol{{
    {{"span_mm", mm, 0.1, 1e4, "distance between the support axes (paper: 26 mm)"}, &BendingSpec::span},
    {{"support_diameter_mm", mm, 0.01, 1e3, "diameter of the two supports (paper: 2 mm thick)"},
     &BendingSpec::support_diameter},
    {{"punch_diameter_mm", mm, 0.01, 1e3, "diameter of the cylindrical punch"}, &BendingSpec::punch_diameter},
    {{"max_displacement_mm", mm, 1e-4, 1e3, "punch travel before it turns back (or stops)"},
     &BendingSpec::max_displacement},
    {{"punch_speed_mm_s", units::mm_per_s, 1e-6, 1e6, "punch speed"}, &BendingSpec::punch_speed},
    {{"spacing_mm", mm, 1e-6, 10.0, "displacement grid of the recorded curve"}, &BendingSpec::spacing},
    {{"ramp_mm", mm, 0.0, 1e3, "punch travel over which its speed rises from zero"}, &BendingSpec::ramp_displacement},
    {flag("unload", "after max_displacement the punch moves back up"), &BendingSpec::unload},
}};
constexpr std::array<Field<BendingSpec>, 1> kAfterWalls{{{max_steps_key(), &BendingSpec::max_steps}}};
constexpr SupportKeys kSupports{
    wall_youngs_key("supports_youngs_modulus_GPa", "Young's modulus of the two supports (default steel)"),
    wall_poisson_key("supports_poisson_ratio", "Poisson ratio of the two supports (default steel)")};
constexpr auto kBending = joined(kProtocol, wall_material_fields<BendingSpec>(kSupports), kAfterWalls);
}  // namespace

Fields<BendingSpec> bending_params() { return kBending; }

BendingSpec read_bending_spec(const ConfigTable& root) {
  BendingSpec s;
  const ConfigTable t = root.table("bending");
  t.read(kBending, s);
  check_wall_materials(t, s, kSupports);
  return s;
}

void check_punch_speed(const ConfigTable& root, const std::vector<Specimen>& specimens, const ModelSpec& model,
                       const BendingSpec& spec) {
  check_run_length(
      root, "bending", specimens, [&](const Specimen& s) { return estimated_steps(s, model, spec); },
      spec.punch_speed, spec.max_steps);
}

}  // namespace aerobpm
