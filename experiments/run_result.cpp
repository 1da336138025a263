#include "experiments/run_result.hpp"

namespace aerobpm {

FinalState final_state(const Simulation& sim) {
  FinalState f;
  const Particles& p = sim.particles();
  const Bonds& b = sim.bonds();
  f.position = p.position;
  f.radius = p.radius;
  f.bond_first = b.first;
  f.bond_second = b.second;
  f.bond_status.resize(b.size());
  f.bond_strain.resize(b.size());
  f.bond_length0 = b.length0;
  f.bond_radius = b.radius;
  for (std::size_t q = 0; q < b.size(); ++q) {
    f.bond_status[q] = static_cast<std::uint8_t>(b.status[q]);
    f.bond_strain[q] = (p.position[b.second[q]] - p.position[b.first[q]]).norm() / b.length0[q] - 1.0;
  }
  return f;
}

RunSummary simulation_summary(const Simulation& sim, double wall_seconds, double dt_min, double dt_max) {
  RunSummary s;
  s.particles = sim.particles().size();
  s.bonds = sim.bonds().size();
  s.steps = sim.step_count();
  s.wall_seconds = wall_seconds;
  s.simulated_seconds = sim.time();
  s.dt_min = dt_min, s.dt_max = dt_max;
  s.bonds_collapsed = sim.count_bonds(BondStatus::collapsed);
  s.bonds_broken = sim.count_bonds(BondStatus::broken);
  s.neighbor_builds = sim.neighbor_builds();
  s.contact_list_refreshes = sim.contact_list_refreshes();
  return s;
}

std::vector<std::pair<std::string, double>> summary_fields(const RunSummary& s) {
  return {{"particles", double(s.particles)},
          {"bonds", double(s.bonds)},
          {"steps", double(s.steps)},
          {"wall_seconds", s.wall_seconds},
          {"simulated_seconds", s.simulated_seconds},
          {"dt_min_s", s.dt_min},
          {"dt_max_s", s.dt_max},
          {"bonds_collapsed", double(s.bonds_collapsed)},
          {"bonds_broken", double(s.bonds_broken)},
          {"neighbor_builds", double(s.neighbor_builds)},
          {"contact_list_refreshes", double(s.contact_list_refreshes)},
          {"max_kinetic_over_elastic", s.max_kinetic_ratio},
          {"kinetic_over_elastic_at_max_strain", s.final_kinetic_ratio},
          {"turn_strain", s.turn_strain},
          {"residual_strain", s.residual_strain},
          {"peak_force_N", s.peak_force},
          {"height_m", s.height},
          {"area_m2", s.area},
          {"max_energy_excess", s.max_energy_excess}};
}

}  // namespace aerobpm
