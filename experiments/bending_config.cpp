#include "experiments/bending_config.hpp"

#include <array>

namespace aerobpm {

namespace {
using units::mm;
constexpr std::array<Field<BendingSpec>, 14> kBending{{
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
    {wall_youngs_key("supports_youngs_modulus_GPa", "Young's modulus of the two supports (default steel)"),
     &BendingSpec::supports_youngs},
    {wall_poisson_key("supports_poisson_ratio", "Poisson ratio of the two supports (default steel)"),
     &BendingSpec::supports_poisson},
    {wall_youngs_key("punch_youngs_modulus_GPa", "Young's modulus of the punch (default steel)"),
     &BendingSpec::punch_youngs},
    {wall_poisson_key("punch_poisson_ratio", "Poisson ratio of the punch (default steel)"), &BendingSpec::punch_poisson},
    {flag("walls_of_particle_material",
          "supports and punch take the particles' modulus and Poisson ratio ([model]) instead of their own keys"),
     &BendingSpec::walls_of_particle_material},
    {max_steps_key(), &BendingSpec::max_steps},
}};
}  // namespace

Fields<BendingSpec> bending_params() { return kBending; }

BendingSpec read_bending_spec(const ConfigTable& root) {
  BendingSpec s;
  const ConfigTable t = root.table("bending");
  t.read(kBending, s);
  if (s.walls_of_particle_material)
    for (const char* key : {"supports_youngs_modulus_GPa", "supports_poisson_ratio", "punch_youngs_modulus_GPa",
                            "punch_poisson_ratio"})
      if (t.has(key)) t.fail(key, "give either walls_of_particle_material = true or the walls' own material, not both");
  return s;
}

void check_punch_speed(const ConfigTable& root, const std::vector<Specimen>& specimens, const ModelSpec& model,
                       const BendingSpec& spec) {
  check_run_length(
      root, "bending", specimens, [&](const Specimen& s) { return estimated_steps(s, model, spec); },
      spec.punch_speed, spec.max_steps);
}

}  // namespace aerobpm
