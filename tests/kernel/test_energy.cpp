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
  double drift;  // least-squares slope of the energy over the run times its length, relative to the mean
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
  // The least-squares slope from every sample. A symplectic integrator's energy error is bounded, and its slow
  // part (beats of the modes) still tilts any fit: at the default step this drift measured -1.6e-4, -1.3e-4,
  // -0.9e-4, +1.4e-4, +1.3e-4 over 0.5, 1, 2, 4, 8 x 1e5 steps (no growth with the length; the fluctuation is
  // 3.7e-3 of the energy), so it is judged against the fluctuation, not against a fixed number.
  const double n = static_cast<double>(e.size()), tm = 0.5 * (n - 1.0);
  double em = 0.0, stt = 0.0, ste = 0.0;
  for (double v : e) em += v / n;
  for (std::size_t k = 0; k < e.size(); ++k) stt += (k - tm) * (k - tm), ste += (k - tm) * (e[k] - em);
  return {a, b, std::sqrt(var / e.size()), ste / stt * (n - 1.0) / em};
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
                            << " (half dt: " << half.fluctuation << "), drift " << full.drift << " (half dt: "
                            << half.drift << ")");
  CHECK(std::abs(full.drift) <= 0.1 * full.fluctuation / full.mean_start);
  CHECK(std::abs(half.drift) <= 0.1 * half.fluctuation / half.mean_start);
  CHECK(full.fluctuation <= 1e-2 * full.mean_start);
  const double ratio = full.fluctuation / half.fluctuation;
  CHECK(ratio > 3.0);
  CHECK(ratio < 5.0);
}
