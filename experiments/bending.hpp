#pragma once
// Three-point bending (docs/model.md section 5): a horizontal cylinder lies on two cylindrical supports (axes across
// the specimen) a span apart; a cylindrical punch at mid-span moves down at constant speed, then optionally back.
// Records the punch force against its displacement, the force on each support and, with tensile breakage on, the
// number of broken bonds; all averaged over the intervals of a fixed displacement grid.
#include <cstdint>
#include <vector>

#include "experiments/curve.hpp"
#include "experiments/ensemble.hpp"
#include "experiments/model.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_length.hpp"
#include "experiments/run_result.hpp"
#include "experiments/wall_materials.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The two supports are the walls the specimen rests on (WallMaterials::support_*).
struct BendingSpec : WallMaterials {
  double span = 26.0 * units::mm;              // between the support axes
  double support_diameter = 2.0 * units::mm;   // the paper's supports are 2 mm thick
  double punch_diameter = 2.0 * units::mm;
  double max_displacement = 4.0 * units::mm;   // punch travel before it turns back (or stops)
  double punch_speed = 500.0 * units::mm_per_s;
  double ramp_displacement = 0.05 * units::mm; // travel over which the punch speed rises from zero (each direction)
  double spacing = 0.02 * units::mm;           // grid of the recorded curve
  bool unload = false;
  // A test estimated to take more time steps per specimen than this is refused before it starts (as compression's).
  double max_steps = kDefaultMaxSteps;

  double support_radius() const { return 0.5 * support_diameter; }
  double punch_radius() const { return 0.5 * punch_diameter; }
  double energy_every() const { return 5.0 * spacing; }  // punch travel between energy samples
};

struct BendingRun {
  Curve curve;                        // force (N) against punch displacement (m)
  CurveBranch support_a, support_b;   // upward force on each support during loading
  CurveBranch broken;                 // broken bonds against displacement (loading)
  RunSummary summary;
  FinalState final_state;
  double peak_force = 0.0;
  double peak_displacement = 0.0;
};
inline auto wire_fields(BendingRun& r) {
  return std::tie(r.curve, r.support_a, r.support_b, r.broken, r.summary, r.final_state, r.peak_force,
                  r.peak_displacement);
}

BendingRun run_bending(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec,
                       Progress& progress = Progress::silent(), std::size_t task = 0);

// The time steps of the whole test on this specimen (loading with its ramp and, with unload, back as far as it
// went, at the initial time step): an estimate, before any step, of how long it runs. Costs one scene set-up.
double estimated_steps(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec);

using BendingEnsemble = Ensemble<BendingRun>;
BendingEnsemble run_bending_ensemble(const std::vector<Specimen>& specimens, const ModelSpec& model,
                                     const BendingSpec& spec, Progress& progress = Progress::silent(),
                                     const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
