#pragma once
// What every virtual experiment run produces besides its curve: a summary of the run and the final state of
// the specimen. Compression and bending fill them the same way.
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kernel/simulation.hpp"

namespace aerobpm {

// What the run did, for the log and the outputs.
struct RunSummary {
  std::size_t particles = 0, bonds = 0;
  std::uint64_t steps = 0;
  double wall_seconds = 0.0, simulated_seconds = 0.0;
  double dt_min = 0.0, dt_max = 0.0;
  std::size_t bonds_collapsed = 0, bonds_broken = 0;
  std::uint64_t neighbor_builds = 0, contact_list_refreshes = 0;  // Verlet lists built, contact lists refreshed
  double max_kinetic_ratio = 0.0;   // largest kinetic / elastic energy seen during loading after ...
  double kinetic_ratio_from = 0.0;  // ... this strain (1 %, or half the test's strain if that is less)
  double final_kinetic_ratio = 0.0; // at the end of loading (compression) ...
  double turn_strain = 0.0;         // ... at this strain; 0 when the experiment has no turning point
  double residual_strain = 0.0;     // compression: where the unloading force vanished
  double peak_force = 0.0;          // bending: largest punch force (N)
  double height = 0.0, area = 0.0;  // initial height and cross-section
  // Compression: the largest (E - E0 - W) / (E0 + W) at the energy checks, E the total energy, W the punch's work.
  // Damping and friction keep it below 0; above 0 the run made energy from nowhere (an instability).
  double max_energy_excess = 0.0;
};

// Final configuration (paper's Figure 6): positions, bond states and residual bond strains.
struct FinalState {
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<std::uint32_t> bond_first, bond_second;
  std::vector<std::uint8_t> bond_status;
  std::vector<double> bond_strain;  // (L - L0) / L0
  std::vector<double> bond_length0, bond_radius;  // m, as the specimen had them (empty in files written before)
};

// Their fields, to pass them between ranks (kernel/wire.hpp). A field added to either struct must be added here:
// the sizes below fail to compile until it is.
inline auto wire_fields(RunSummary& s) {
  static_assert(sizeof(RunSummary) == 20 * 8, "RunSummary changed: update its wire_fields");
  return std::tie(s.particles, s.bonds, s.steps, s.wall_seconds, s.simulated_seconds, s.dt_min, s.dt_max,
                  s.bonds_collapsed, s.bonds_broken, s.neighbor_builds, s.contact_list_refreshes, s.max_kinetic_ratio,
                  s.kinetic_ratio_from, s.final_kinetic_ratio, s.turn_strain, s.residual_strain, s.peak_force,
                  s.height, s.area, s.max_energy_excess);
}
inline auto wire_fields(FinalState& f) {
  static_assert(sizeof(FinalState) == 8 * sizeof(std::vector<double>), "FinalState changed: update its wire_fields");
  return std::tie(f.position, f.radius, f.bond_first, f.bond_second, f.bond_status, f.bond_strain, f.bond_length0,
                  f.bond_radius);
}

// The parts of a run's summary every experiment fills the same way: sizes, steps, times, bond states.
RunSummary simulation_summary(const Simulation& sim, double wall_seconds, double dt_min, double dt_max);
FinalState final_state(const Simulation& sim);
// The summary as (name with unit, value) pairs, for the HDF5 attributes of the results.
std::vector<std::pair<std::string, double>> summary_fields(const RunSummary& s);

}  // namespace aerobpm
