// The corners of the calibration's shipped bounds (configs/calibration/*.toml: eps_y 0.5-20 %, beta -3 to -0.01,
// alpha 1-300) and the box's centre, each over perturbed realisations, at the default time-step safety and with no
// retry: a calibration's global phase runs such points, so each must be a stable run (docs/kernel.md, "Instability").
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "experiments/compression.hpp"
#include "kernel/simulation.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"

using namespace aerobpm;

namespace {
struct Corner {
  double eps_y, beta, alpha;
};

// The eight corners (alpha on a log scale, as the calibration searches it) and the centre.
std::vector<Corner> box_points() {
  const std::array<double, 2> eps{0.005, 0.2}, beta{-3.0, -0.01}, alpha{1.0, 300.0};
  std::vector<Corner> out;
  for (double e : eps)
    for (double b : beta)
      for (double a : alpha) out.push_back({e, b, a});
  out.push_back({0.5 * (eps[0] + eps[1]), 0.5 * (beta[0] + beta[1]), std::sqrt(alpha[0] * alpha[1])});
  return out;
}

// Runs every point `realisations` times (E_b perturbed by k * 1e-9 relative: each a new realisation of the
// chaotic run; alpha alone would change nothing where no collapsed bond is pulled back) and checks that none goes unstable and that none makes energy from nowhere beyond 2 % of the work.
void run_matrix(const std::string& specimen_config, int realisations) {
  GeneratorSpec g = load_generator_spec(std::string(AEROBPM_SOURCE_DIR) + "/configs/specimens/" + specimen_config);
  g.seed = 171;
  const Specimen specimen = generate(g);
  CompressionSpec spec;
  spec.punch_speed = 2.0;  // m/s, the calibrations' speed
  spec.unstable_retries = 0;
  int runs = 0, unstable = 0;
  double worst_excess = -1.0;
  for (const Corner& c : box_points()) {
    for (int k = 0; k < realisations; ++k) {
      ModelSpec m;
      m.bond_youngs = 20e6 * (1.0 + 1e-9 * k);
      m.particle_youngs_ratio = 0.3;  // the shipped configs' (contacts: their defaults, as the configs set them)
      m.bond_law = AerogelLaw{c.eps_y, c.beta, c.alpha};
      ++runs;
      try {
        const CompressionRun r = run_compression(specimen, m, spec);
        worst_excess = std::max(worst_excess, r.summary.max_energy_excess);
        INFO(fmt::format("{}: eps_y {} beta {} alpha {} realisation {}", specimen_config, c.eps_y, c.beta, c.alpha, k));
        CHECK(r.summary.max_energy_excess <= 0.02);
      } catch (const SimulationError& e) {
        ++unstable;
        FAIL_CHECK(fmt::format("{}: eps_y {} beta {} alpha {} realisation {}: {}", specimen_config, c.eps_y, c.beta,
                               c.alpha, k, e.what()));
      }
    }
  }
  WARN(fmt::format("{}: {} runs, {} unstable, largest energy excess {:+.3g} of the work", specimen_config, runs,
                   unstable, worst_excess));
  CHECK(unstable == 0);
}
}  // namespace

TEST_CASE("the calibration box's corners and centre on cg_300: 9 points x 8 realisations, all stable",
          "[corners][slow]") {
  run_matrix("cg_300.toml", 8);
}

TEST_CASE("the calibration box's corners and centre on cg_1k: 9 points x 8 realisations, all stable",
          "[corners][slow]") {
  run_matrix("cg_1k.toml", 8);
}
