#pragma once
// Uniaxial load/unload compression (docs/model.md section 5): the specimen stands on a fixed platform; a flat punch
// moves down at constant speed to the target strain, then up until its force stays zero.
// Stress = punch force / initial cross-section, strain = punch travel / initial height; both branches on a fixed
// strain grid, the force averaged over each grid interval.
#include <string>
#include <vector>

#include "experiments/curve.hpp"
#include "experiments/ensemble.hpp"
#include "experiments/model.hpp"
#include "experiments/progress.hpp"
#include "experiments/run_length.hpp"
#include "experiments/run_result.hpp"
#include "experiments/wall_materials.hpp"
#include "kernel/simulation.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// The platform is the wall the specimen rests on (WallMaterials::support_*).
struct CompressionSpec : WallMaterials {
  double max_strain = 0.4;
  double punch_speed = 250.0 * units::mm_per_s;  // the convergence study's (docs/compression.md)
  double strain_spacing = 0.002;  // grid of the recorded curve
  bool unload = true;
  double release_strain = 0.01;   // unloading ends once the punch force has been zero over this much strain
  double energy_every = 0.005;    // strain between energy samples (kinetic / elastic ratio)
  // Each branch starts from rest: the punch speed rises linearly over this much strain (travelled at half speed
  // on average). A punch that hits the specimen at full speed sends a stress wave through it that rings through
  // the whole elastic range.
  double ramp_strain = 0.005;
  // ... and runs slower over its first slow_strain (loading) or slow_unload_strain (unloading): the elastic range
  // rings at speeds the plastic plateau tolerates (docs/compression.md). The slow speed is slow_speed_ratio times
  // the punch speed, but never below slow_min_speed (the elastic slope is converged there: a slower start only
  // costs steps) nor above the punch speed.
  double slow_strain = 0.05;
  double slow_unload_strain = 0.0;
  double slow_speed_ratio = 0.25;
  double slow_min_speed = 250.0 * units::mm_per_s;
  double slow_transition_strain = 0.02;  // ... from which the speed rises linearly (in strain) to the full one
  // Stress = punch force / pi R^2: R the nominal cylinder's radius (the specimen config's), or with
  // particle_cross_section the packing's own, the largest distance of a sphere's surface from its axis (the centre
  // of the spheres' extent in x and y); an imported packing need not fill its config's cylinder.
  bool particle_cross_section = false;
  // A run that goes unstable (a SimulationError) is run again at half the time step safety, up to this many
  // times, with a warning. 0 for a user's own run (the error tells what to change); a calibration sets its
  // [calibration] unstable_retries, so that one pathological point of the box does not end the fit.
  int unstable_retries = 0;
  // A test estimated to take more time steps per specimen than this is refused before it starts (a punch speed
  // mistyped by orders of magnitude would run for days): the key to raise for a long run on purpose.
  double max_steps = kDefaultMaxSteps;
};

struct CompressionRun {
  Curve curve;
  RunSummary summary;
  FinalState final_state;
};
inline auto wire_fields(CompressionRun& r) { return std::tie(r.curve, r.summary, r.final_state); }

// The scene of the test: the specimen with the model's materials, the platform touching its lowest sphere from
// below and the punch its highest from above, each wall of its configured material. height and top receive the
// specimen's initial height and the punch's initial position.
Scene compression_scene(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec, double& height,
                        double& top);
// The cross-section the punch force is divided by (see CompressionSpec::particle_cross_section).
double compression_area(const Specimen& specimen, const CompressionSpec& spec);

CompressionRun run_compression(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec,
                               Progress& progress = Progress::silent(), std::size_t task = 0);

// Time steps the punch, at full speed, takes to cross one interval of the strain grid on this specimen with this
// model (at the initial time step). Costs one scene set-up, no steps.
double steps_per_grid_interval(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec);
// Fewer than kMinStepsPerGridInterval leaves points of the curve without a sample (refused); fewer than
// kQuasiStaticStepsPerGridInterval samples it coarsely, at speeds far from quasi-static (a warning).
inline constexpr double kMinStepsPerGridInterval = 1.0;
inline constexpr double kQuasiStaticStepsPerGridInterval = 10.0;
// The time steps of the whole test on this specimen (loading, with its slow start and ramp, and unloading as far
// back as the turning strain, at the initial time step): an estimate, before any step, of how long it runs.
double estimated_steps(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec);
// What is wrong with a speed that gives `steps` per grid interval, with the fastest speed that would do.
std::string punch_speed_problem(double steps, const CompressionSpec& spec);

using EnsembleRun = Ensemble<CompressionRun>;

// The ensembles of several models on the same specimens at once (a profile's points, a calibration's
// independent evaluations): every (model, specimen) pair is an item spread over the ranks.
std::vector<EnsembleRun> run_compression_ensembles(const std::vector<Specimen>& specimens,
                                                   const std::vector<ModelSpec>& models, const CompressionSpec& spec,
                                                   const Ranks& ranks, Progress& progress = Progress::silent());

// Runs every specimen and averages the curves. The specimens are spread over the ranks; a rank's run side by
// side (one thread each) when it has several and they are small enough that this beats threads inside one run
// (see docs/compression.md).
EnsembleRun run_compression_ensemble(const std::vector<Specimen>& specimens, const ModelSpec& model,
                                     const CompressionSpec& spec, Progress& progress = Progress::silent(),
                                     const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
