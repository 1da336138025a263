#include "experiments/run_length.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "experiments/progress.hpp"

namespace aerobpm {

double ramped_travel(double distance, double ramp) {
  if (ramp <= 0.0) return distance;
  // Within the ramp s = v^2 t^2 / (4 ramp): `distance` takes t = 2 sqrt(distance ramp) / v.
  return distance >= ramp ? distance + ramp : 2.0 * std::sqrt(distance * ramp);
}

void check_run_length(const ConfigTable& root, std::string_view table, const std::vector<Specimen>& specimens,
                      const std::function<double(const Specimen&)>& steps, double punch_speed, double max_steps,
                      std::string_view option) {
  double most = 0.0;
  std::size_t largest = 0;
  for (const Specimen& specimen : specimens) {
    most = std::max(most, steps(specimen));
    largest = std::max(largest, specimen.particles.size() + specimen.bonds.size());
  }
  const double wall = most * static_cast<double>(largest) / kElementStepsPerSecond;
  const std::string estimate = fmt::format(
      "about {:.3g} time steps per specimen, {} of wall time per specimen on one core", most,
      wall < 86400.0 ? format_duration(wall) : fmt::format("{:.3g} days", wall / 86400.0));
  if (most <= max_steps) {
    spdlog::info("the test takes {}", estimate);
    return;
  }
  const std::string problem = fmt::format(
      "at {:.6g} mm/s the test would take {} (at {:g} particle-and-bond steps per second): more than "
      "[{}] max_steps = {:g}; give a faster punch, or raise max_steps to run it anyway",
      punch_speed * 1e3, estimate, kElementStepsPerSecond, table, max_steps);
  if (!option.empty()) throw std::invalid_argument(fmt::format("{}: {}", option, problem));
  root.table(table).fail("punch_speed_mm_s", problem);
}

}  // namespace aerobpm
