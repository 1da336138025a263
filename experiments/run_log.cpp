#include "experiments/run_log.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace aerobpm {

void log_model(const ModelSpec& m) {
  std::string params;
  for (std::size_t k = 0; k < parameter_count(m.bond_law); ++k)
    params += fmt::format(" {}={:.6g}", parameter_spec(m.bond_law, k).key,
                          parameter(m.bond_law, k) / parameter_spec(m.bond_law, k).to_si);
  spdlog::info("bond law {}:{}; E_b = {:.6g} MPa, particle E = {:.6g} MPa; effects: {}", bond_law_name(m.bond_law),
               params, m.bond_youngs * 1e-6, m.particle_youngs() * 1e-6, m.effects.describe());
}

std::vector<Specimen> make_specimens_logged(const SpecimenSource& source) {
  std::vector<Specimen> s = make_specimens(source);
  for (std::size_t k = 0; k < s.size(); ++k)
    spdlog::info("specimen {} (seed {}): {} particles, {} bonds, {:.2f} bonds/particle, generated in {:.1f} s", k + 1,
                 s[k].spec.seed, s[k].stats.particles, s[k].stats.bonds, s[k].stats.bonds_per_particle,
                 s[k].stats.seconds);
  return s;
}

void log_ensemble_time(std::size_t runs, double wall_seconds, bool side_by_side, const Ranks& ranks) {
  const std::string threads = side_by_side ? "specimens in parallel, one thread each" : "threads inside each run";
  spdlog::info("{} specimen(s) in {:.1f} s wall time ({})", runs, wall_seconds,
               ranks.size() > 1 ? fmt::format("over {} ranks; on rank 0 {}", ranks.size(), threads) : threads);
}

void log_summary(const RunSummary& s) {
  std::string energy = fmt::format("kinetic/elastic energy at most {:.3g} during loading", s.max_kinetic_ratio);
  if (s.turn_strain > 0.0)  // compression
    energy += fmt::format(" past strain {:.3g}, {:.3g} at the turn (strain {:.4f}); energy balance at most {:+.2g} of "
                          "the work put in; residual strain {:.4f}",
                          s.kinetic_ratio_from, s.final_kinetic_ratio, s.turn_strain, s.max_energy_excess,
                          s.residual_strain);
  spdlog::info("run: {} particles, {} bonds; {} steps (dt {:.3g} .. {:.3g} s), {:.1f} s wall; {} bonds collapsed; {}; "
               "{} Verlet list builds, {} contact list refreshes",
               s.particles, s.bonds, s.steps, s.dt_min, s.dt_max, s.wall_seconds, s.bonds_collapsed, energy,
               s.neighbor_builds, s.contact_list_refreshes);
}

}  // namespace aerobpm
