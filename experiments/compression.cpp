#include "experiments/compression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <spdlog/spdlog.h>

#include "kernel/simulation.hpp"

namespace aerobpm {

namespace {
// Vertical extent of the specimen: the platform and the punch start touching its lowest and highest sphere.
std::pair<double, double> vertical_extent(const Particles& p) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.position[i].z() - p.radius[i]);
    hi = std::max(hi, p.position[i].z() + p.radius[i]);
  }
  return {lo, hi};
}

// The largest distance of a sphere's surface from the vertical axis through the centre of the spheres' extent.
double packing_radius(const Particles& p) {
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo_x = std::min(lo_x, p.position[i].x() - p.radius[i]), hi_x = std::max(hi_x, p.position[i].x() + p.radius[i]);
    lo_y = std::min(lo_y, p.position[i].y() - p.radius[i]), hi_y = std::max(hi_y, p.position[i].y() + p.radius[i]);
  }
  const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    r = std::max(r, std::hypot(p.position[i].x() - cx, p.position[i].y() - cy) + p.radius[i]);
  return r;
}

class CompressionProtocol {
 public:
  CompressionProtocol(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec)
      : spec_(spec), sim_(compression_scene(specimen, model, spec, height_, top_)),
        area_(compression_area(specimen, spec)),
        load_(spec.strain_spacing), unload_(spec.strain_spacing),
        slow_ratio_(std::min(1.0, std::max(spec.slow_speed_ratio, spec.slow_min_speed / spec.punch_speed))) {}

  // Time steps the punch takes at full speed to cross one interval of the strain grid, at the initial time step.
  double steps_per_grid_interval() const {
    return spec_.strain_spacing * height_ / (spec_.punch_speed * sim_.time_step());
  }

  double time_step() const { return sim_.time_step(); }

  CompressionRun run(Progress& progress, std::size_t task) {
    const auto t0 = std::chrono::steady_clock::now();
    dt_min_ = dt_max_ = sim_.time_step();
    energy0_ = sim_.energy().total();
    max_energy_excess_ = -std::numeric_limits<double>::infinity();
    travel(-spec_.punch_speed, progress, task);
    final_kinetic_ratio_ = kinetic_ratio();
    max_kinetic_ratio_ = std::max(max_kinetic_ratio_, final_kinetic_ratio_);
    turn_strain_ = strain();
    if (spec_.unload) travel(+spec_.punch_speed, progress, task);
    CompressionRun out;
    out.curve.load = load_.branch(false);
    out.curve.unload = unload_.branch(true);
    RunSummary& s = out.summary;
    s = simulation_summary(sim_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                           dt_min_, dt_max_);
    s.max_kinetic_ratio = max_kinetic_ratio_;
    s.kinetic_ratio_from = kinetic_ratio_from();
    s.final_kinetic_ratio = final_kinetic_ratio_;
    s.turn_strain = turn_strain_;
    s.residual_strain = residual_strain_;
    s.height = height_, s.area = area_;
    s.max_energy_excess = std::isfinite(max_energy_excess_) ? max_energy_excess_ : 0.0;
    out.final_state = final_state(sim_);
    progress.update(task, 1.0, "done");
    return out;
  }

 private:
  double strain() const { return (top_ - sim_.scene().walls[1].point.z()) / height_; }
  double punch_force() const { return sim_.scene().walls[1].force.z(); }
  // The energy ratio is large and meaningless while the first contacts form (little elastic energy yet): it is
  // tracked from 1 % strain on, or from half the test's strain in a shorter test.
  double kinetic_ratio_from() const { return std::min(0.01, 0.5 * spec_.max_strain); }
  double kinetic_ratio() const {
    const Energy e = sim_.energy();
    return e.elastic() > 0.0 ? e.kinetic() / e.elastic() : 0.0;
  }
  double punch_power() const { return -sim_.scene().walls[1].force.dot(sim_.scene().walls[1].velocity); }
  void check_energy() {
    const double in = energy0_ + work_;
    if (in > 0.0) max_energy_excess_ = std::max(max_energy_excess_, (sim_.energy().total() - in) / in);
  }

  // The speed factor of the slow start: slow_ratio_ up to slow_end, then rising linearly (in strain) to 1 over
  // slow_transition_strain. A sudden jump to full speed sent a stress wave through the specimen that showed as a
  // bump in the curve at slow_end.
  double slow_factor(double moved, double slow_end) const {
    const double ratio = slow_ratio_;
    if (moved < slow_end) return ratio;
    const double width = spec_.slow_transition_strain;
    if (slow_end <= 0.0 || width <= 0.0 || moved >= slow_end + width) return 1.0;
    return ratio + (1.0 - ratio) * (moved - slow_end) / width;
  }

  // Moves the punch at velocity v (down < 0: loading) until the branch's end, recording the averaged force.
  void travel(double v, Progress& progress, std::size_t task) {
    const bool loading = v < 0.0;
    StrainGridAverager& grid = loading ? load_ : unload_;
    double zero_run = 0.0, next_energy = strain() + (loading ? spec_.energy_every : -spec_.energy_every);
    const double start = strain(), ramp = std::max(spec_.ramp_strain, 1e-12);
    for (;;) {
      // Speed rising linearly in time until the punch has moved `ramp`: then s ~ t^2, so v(s) = v sqrt(s / ramp)
      // (started at a thousandth of v, since v(0) = 0 would never move).
      const double moved = std::abs(strain() - start);
      // ramp_strain = 0: the full speed from the first step.
      const double ramp_factor =
          spec_.ramp_strain <= 0.0 || moved >= ramp ? 1.0 : std::max(std::sqrt(moved / ramp), 1e-3);
      const double slow = slow_factor(moved, loading ? spec_.slow_strain : spec_.slow_unload_strain);
      sim_.wall(1).velocity = Vec3(0, 0, v * ramp_factor * slow);
      const double before = strain(), power_before = punch_power(), dt = sim_.time_step();
      sim_.step();
      const double after = strain();
      work_ += 0.5 * (power_before + punch_power()) * dt;
      const double stress = punch_force() / area_;
      grid.add(before, after, stress);
      dt_min_ = std::min(dt_min_, sim_.time_step()), dt_max_ = std::max(dt_max_, sim_.time_step());
      const bool sample = loading ? after >= next_energy : after <= next_energy;
      if (sample) {
        next_energy += loading ? spec_.energy_every : -spec_.energy_every;
        last_ratio_ = kinetic_ratio();
        check_energy();
        if (loading && after > kinetic_ratio_from()) max_kinetic_ratio_ = std::max(max_kinetic_ratio_, last_ratio_);
      }
      // Reported between the energy samples too, which a slow punch takes long to reach (Progress throttles).
      if (sample || ++steps_unreported_ >= kStepsPerProgressReport) {
        steps_unreported_ = 0;
        const double load_share = spec_.unload ? 0.5 : 1.0;  // of the whole run, for the time left
        const double done = loading ? load_share * after / spec_.max_strain
                                    : 0.5 + 0.5 * (spec_.max_strain - after) / spec_.max_strain;
        progress.update(task, done, fmt::format("strain {:.4f} stress {:.4g} MPa Ekin/Eel {:.2g}", after,
                                                stress * 1e-6, last_ratio_));
      }
      if (loading) {
        if (after >= spec_.max_strain) return;
        continue;
      }
      // Unloading: stop once the punch has been free over release_strain (or is back where it started).
      if (punch_force() <= 0.0) {
        if (zero_run == 0.0) residual_strain_ = before;
        zero_run += before - after;
      } else {
        zero_run = 0.0;
      }
      if (zero_run >= spec_.release_strain || after <= 0.0) return;
    }
  }

  CompressionSpec spec_;
  double height_ = 0.0, top_ = 0.0;
  Simulation sim_;
  double area_;
  StrainGridAverager load_, unload_;
  // The slow start's speed as a fraction of the punch speed: slow_speed_ratio, raised to slow_min_speed, at most 1.
  double slow_ratio_;
  double dt_min_ = 0.0, dt_max_ = 0.0, max_kinetic_ratio_ = 0.0, final_kinetic_ratio_ = 0.0;
  double last_ratio_ = 0.0;  // the latest energy sample, for the progress line
  int steps_unreported_ = 0;
  double residual_strain_ = 0.0, turn_strain_ = 0.0;
  double energy0_ = 0.0, work_ = 0.0, max_energy_excess_ = 0.0;
};
}  // namespace

Scene compression_scene(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec, double& height,
                        double& top) {
  if (specimen.spec.shape.horizontal)
    throw std::invalid_argument("compression needs a vertical specimen (shape.horizontal = false)");
  Scene s = make_scene(specimen, model);
  const auto [lo, hi] = vertical_extent(s.particles);
  height = hi - lo;
  top = hi;
  s.walls.push_back(Wall::plane("platform", Vec3(0, 0, lo), Vec3::UnitZ()));
  s.walls.push_back(Wall::plane("punch", Vec3(0, 0, hi), -Vec3::UnitZ()));
  spec.apply(s.walls[0], false, model);
  spec.apply(s.walls[1], true, model);
  s.effects.wall_contacts = true;  // the experiment needs them whatever the model says
  return s;
}

double compression_area(const Specimen& specimen, const CompressionSpec& spec) {
  const double r = spec.particle_cross_section ? packing_radius(specimen.particles) : specimen.spec.shape.radius();
  return std::numbers::pi * r * r;
}

CompressionRun run_compression(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec,
                               Progress& progress, std::size_t task) {
  if (!(spec.max_strain > 0.0 && spec.max_strain < 1.0)) throw std::invalid_argument("max_strain must be in (0, 1)");
  if (!(spec.punch_speed > 0.0)) throw std::invalid_argument("punch speed must be > 0");
  ModelSpec m = model;
  for (int attempt = 0;; ++attempt) {
    try {
      return CompressionProtocol(specimen, m, spec).run(progress, task);
    } catch (const SimulationError& e) {
      if (attempt >= spec.unstable_retries) throw;
      m.solver.time_step_safety *= 0.5;
      spdlog::warn("{} Running it again at time_step_safety = {:.4g} (retry {} of {}).", e.what(),
                   m.solver.time_step_safety, attempt + 1, spec.unstable_retries);
    }
  }
}

double steps_per_grid_interval(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec) {
  return CompressionProtocol(specimen, model, spec).steps_per_grid_interval();
}

double estimated_steps(const Specimen& specimen, const ModelSpec& model, const CompressionSpec& spec) {
  const double per_strain = steps_per_grid_interval(specimen, model, spec) / spec.strain_spacing;
  const double ratio = std::min(1.0, std::max(spec.slow_speed_ratio, spec.slow_min_speed / spec.punch_speed));
  // Strain travelled, the slow part weighted by how much slower than full speed it runs.
  const auto branch = [&](double slow) {
    const double s = std::min(slow, spec.max_strain);
    return ramped_travel(spec.max_strain, spec.ramp_strain) + s / ratio - s;
  };
  return per_strain * (branch(spec.slow_strain) + (spec.unload ? branch(spec.slow_unload_strain) : 0.0));
}

std::string punch_speed_problem(double steps, const CompressionSpec& spec) {
  return fmt::format("at {:.6g} mm/s the punch crosses a strain interval of the recorded curve ({}) in {:.3g} time "
                     "steps, fewer than {:.0f}: {}; at most {:.4g} mm/s for this specimen and model",
                     spec.punch_speed * 1e3, spec.strain_spacing, steps,
                     steps < kMinStepsPerGridInterval ? kMinStepsPerGridInterval : kQuasiStaticStepsPerGridInterval,
                     steps < kMinStepsPerGridInterval ? "points of the curve would have no sample at all"
                                                      : "the curve is sampled coarsely and the run far from quasi-static",
                     spec.punch_speed * 1e3 * steps /
                         (steps < kMinStepsPerGridInterval ? kMinStepsPerGridInterval : kQuasiStaticStepsPerGridInterval));
}

std::vector<EnsembleRun> run_compression_ensembles(const std::vector<Specimen>& specimens,
                                                   const std::vector<ModelSpec>& models, const CompressionSpec& spec,
                                                   const Ranks& ranks, Progress& progress) {
  return run_ensembles<CompressionRun>(
      specimens, models.size(),
      [&](const Specimen& s, std::size_t, std::size_t m, std::size_t task) {
        return run_compression(s, models[m], spec, progress, task);
      },
      [&](std::size_t m) { return fmt::format("model {} of {}", m + 1, models.size()); }, ranks);
}

EnsembleRun run_compression_ensemble(const std::vector<Specimen>& specimens, const ModelSpec& model,
                                     const CompressionSpec& spec, Progress& progress, const Ranks& ranks) {
  return run_ensemble<CompressionRun>(
      specimens, [&](const Specimen& s, std::size_t task) { return run_compression(s, model, spec, progress, task); },
      ranks);
}

}  // namespace aerobpm
