#include "experiments/bending_config.hpp"

#include <array>

namespace aerobpm {

namespace {
constexpr std::array kBending{
    ParamSpec{"span_mm", 1e-3, 26.0, 0.1, 1e4, "distance between the support axes (paper: 26 mm)"},
    ParamSpec{"support_diameter_mm", 1e-3, 2.0, 0.01, 1e3, "diameter of the two supports (paper: 2 mm thick)"},
    ParamSpec{"punch_diameter_mm", 1e-3, 2.0, 0.01, 1e3, "diameter of the cylindrical punch"},
    ParamSpec{"max_displacement_mm", 1e-3, 4.0, 1e-4, 1e3, "punch travel before it turns back (or stops)"},
    ParamSpec{"punch_speed_mm_s", 1e-3, 500.0, 1e-6, 1e6, "punch speed"},
    ParamSpec{"spacing_mm", 1e-3, 0.02, 1e-6, 10.0, "displacement grid of the recorded curve"},
    ParamSpec{"ramp_mm", 1e-3, 0.05, 0.0, 1e3, "punch travel over which its speed rises from zero"},
};
}  // namespace

std::span<const ParamSpec> bending_params() { return kBending; }

BendingSpec read_bending_spec(const ConfigTable& root) {
  const ConfigTable t = root.table("bending");
  BendingSpec s;
  s.span = t.param(kBending[0]);
  s.support_radius = 0.5 * t.param(kBending[1]);
  s.punch_radius = 0.5 * t.param(kBending[2]);
  s.max_displacement = t.param(kBending[3]);
  s.punch_speed = t.param(kBending[4]);
  s.spacing = t.param(kBending[5]);
  s.ramp_displacement = t.param(kBending[6]);
  s.energy_every = 5.0 * s.spacing;
  s.unload = t.boolean("unload", false);
  return s;
}

}  // namespace aerobpm
