#pragma once
// How long a test runs, known before its first step (compression and bending alike): the punch's travel in time
// steps, announced, and a test longer than its table's max_steps refused, since a punch speed mistyped by orders
// of magnitude would run for days or years.
#include <functional>
#include <string_view>
#include <vector>

#include "io/config.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The kernel's speed for the wall-time estimate: (particles + bonds) x steps per second on one core, measured
// with cg_300 on the project's machine (docs/compression.md); only an order of magnitude.
inline constexpr double kElementStepsPerSecond = 2e7;
// The default of max_steps (time steps per specimen).
inline constexpr double kDefaultMaxSteps = 1e9;

// The declaration of [compression] and [bending] max_steps.
constexpr ParamSpec max_steps_key() {
  return {"max_steps", 1.0, 1e3, 1e15,
          "refuse a test estimated to take more time steps per specimen (a mistyped punch speed); raise it for a long "
          "run on purpose"};
}

// The travel at full speed that takes as long as `distance` from rest, the speed rising linearly in time over the
// first `ramp` (as every branch of the tests starts): v(s) = v sqrt(s / ramp), so the ramp takes twice as long
// as at full speed.
double ramped_travel(double distance, double ramp);

// Announces the test's length, `steps(specimen)` time steps at most over the specimens and the wall time that
// makes for the largest, and refuses one longer than max_steps: the message names `option` when the speed came
// from one (e.g. "--speed"), else [table] punch_speed_mm_s of root.
void check_run_length(const ConfigTable& root, std::string_view table, const std::vector<Specimen>& specimens,
                      const std::function<double(const Specimen&)>& steps, double punch_speed, double max_steps,
                      std::string_view option = {});

}  // namespace aerobpm
