// Energy conservation of an undamped bonded cluster (no contacts): the integrator and the incremental beam are
// consistent with the stored elastic energy of every bond mode.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "kernel/simulation.hpp"
#include "tests/kernel/scenes.hpp"

using namespace aerobpm;

namespace {
struct EnergyTrace {
  double mean_start, mean_end, fluctuation;  // fluctuation: standard deviation about the running mean
};

// Runs `duration` seconds, sampling the total energy; compares the mean of the first and last tenth.
EnergyTrace trace(double safety, double duration) {
  Scene s = test::bonded_block(4, 4, 4, 7);
  s.bond_law = LinearElasticLaw{};
  s.effects = Effects{};
  s.effects.particle_contacts = s.effects.wall_contacts = s.effects.rolling_resistance = false;
  s.solver.time_step_safety = safety;
  test::shake(s, 1e-3, 5.0, 11);
  Simulation sim(s);
  const auto steps = static_cast<std::uint64_t>(duration / sim.time_step());
  std::vector<double> e;
  const std::uint64_t every = std::max<std::uint64_t>(1, steps / 4000);
  for (std::uint64_t k = 0; k < steps; k += every) {
    sim.advance(every);
    e.push_back(sim.energy().total());
  }
  const std::size_t tenth = e.size() / 10;
  double a = 0.0, b = 0.0;
  for (std::size_t k = 0; k < tenth; ++k) a += e[k], b += e[e.size() - 1 - k];
  a /= tenth, b /= tenth;
  const double mean = 0.5 * (a + b);
  double var = 0.0;
  for (double v : e) var += (v - mean) * (v - mean);
  return {a, b, std::sqrt(var / e.size())};
}
}  // namespace

TEST_CASE("undamped bonded cluster: no energy drift over 1e5 steps, fluctuation ~ dt^2", "[energy]") {
  Scene probe = test::bonded_block(4, 4, 4, 7);
  probe.bond_law = LinearElasticLaw{};
  probe.effects.particle_contacts = probe.effects.wall_contacts = false;
  const double dt = Simulation(probe).time_step();
  const double duration = 1e5 * dt;  // 1e5 steps at the chosen time step
  const EnergyTrace full = trace(probe.solver.time_step_safety, duration);
  const EnergyTrace half = trace(0.5 * probe.solver.time_step_safety, duration);
  INFO("mean energy start " << full.mean_start << " end " << full.mean_end << " fluctuation " << full.fluctuation
                            << " (half dt: " << half.fluctuation << ")");
  CHECK(std::abs(full.mean_end - full.mean_start) <= 1e-4 * full.mean_start);
  CHECK(std::abs(half.mean_end - half.mean_start) <= 1e-4 * half.mean_start);
  const double ratio = full.fluctuation / half.fluctuation;
  CHECK(ratio > 3.0);
  CHECK(ratio < 5.0);
}
