#include "experiments/compression_config.hpp"

#include <array>

namespace aerobpm {

namespace {
constexpr std::array kCompression{
    ParamSpec{"max_strain", 1.0, 0.4, 1e-4, 0.95, "strain at which the punch turns back (paper: 0.4)"},
    ParamSpec{"punch_speed_mm_s", 1e-3, 250.0, 1e-6, 1e6,
              "punch speed (default from the convergence study in docs/compression.md)"},
    ParamSpec{"strain_spacing", 1.0, 0.002, 1e-6, 0.1, "strain grid of the recorded curve"},
    ParamSpec{"release_strain", 1.0, 0.01, 0.0, 0.5,
              "unloading ends once the punch force has been zero over this much strain"},
    ParamSpec{"energy_every", 1.0, 0.005, 1e-5, 0.5, "strain between kinetic / elastic energy samples"},
    ParamSpec{"ramp_strain", 1.0, 0.005, 0.0, 0.5, "each branch starts from rest: the speed rises over this strain"},
    ParamSpec{"slow_strain", 1.0, 0.05, 0.0, 1.0, "the loading runs slower over its first slow_strain"},
    ParamSpec{"slow_unload_strain", 1.0, 0.0, 0.0, 1.0, "the unloading runs slower over its first slow_unload_strain"},
    ParamSpec{"slow_speed_ratio", 1.0, 0.25, 1e-3, 1.0, "speed over slow_strain, as a fraction of the punch speed"},
    ParamSpec{"slow_transition_strain", 1.0, 0.02, 0.0, 1.0, "after slow_strain the speed rises to the full one over this"},
};
}  // namespace

std::span<const ParamSpec> compression_params() { return kCompression; }

CompressionSpec read_compression_spec(const ConfigTable& root) {
  const ConfigTable t = root.table("compression");
  CompressionSpec s;
  s.max_strain = t.param(kCompression[0]);
  s.punch_speed = t.param(kCompression[1]);
  s.strain_spacing = t.param(kCompression[2]);
  s.release_strain = t.param(kCompression[3]);
  s.energy_every = t.param(kCompression[4]);
  s.ramp_strain = t.param(kCompression[5]);
  s.slow_strain = t.param(kCompression[6]);
  s.slow_unload_strain = t.param(kCompression[7]);
  s.slow_speed_ratio = t.param(kCompression[8]);
  s.slow_transition_strain = t.param(kCompression[9]);
  s.unload = t.boolean("unload", true);
  return s;
}

}  // namespace aerobpm
