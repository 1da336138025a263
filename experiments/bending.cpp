#include "experiments/bending.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>

namespace aerobpm {

namespace {
struct Extent {
  double x_mid, width;
};

// Height of the axis of a cylinder (axis along y, at x = x_axis, radius R) that just touches the specimen from
// below (below = true) or from above. The specimen's surface is rough on the particle scale, so placing the
// cylinders at the specimen's global extremes would leave gaps of up to a particle diameter at the supports.
double touching_axis_height(const Particles& p, double x_axis, double R, bool below) {
  double best = below ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double reach = R + p.radius[i], dx = p.position[i].x() - x_axis;
    if (std::abs(dx) >= reach) continue;
    const double dz = std::sqrt(reach * reach - dx * dx);
    best = below ? std::min(best, p.position[i].z() - dz) : std::max(best, p.position[i].z() + dz);
  }
  return best;
}

Extent specimen_extent(const Particles& p) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double r = p.radius[i];
    xlo = std::min(xlo, x.x() - r), xhi = std::max(xhi, x.x() + r);
    ylo = std::min(ylo, x.y() - r), yhi = std::max(yhi, x.y() + r);
  }
  return {0.5 * (xlo + xhi), yhi - ylo};
}

class BendingProtocol {
 public:
  BendingProtocol(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec)
      : spec_(spec), sim_(make_bending_scene(specimen, model, spec, top_)), force_(spec.spacing),
        support_a_(spec.spacing), support_b_(spec.spacing), broken_(spec.spacing), unload_(spec.spacing) {}

  double time_step() const { return sim_.time_step(); }

  BendingRun run(Progress& progress, std::size_t task) {
    const auto t0 = std::chrono::steady_clock::now();
    dt_min_ = dt_max_ = sim_.time_step();
    travel(-spec_.punch_speed, progress, task);
    if (spec_.unload) travel(+spec_.punch_speed, progress, task);
    BendingRun out;
    out.curve.load = force_.branch(false);
    out.curve.unload = unload_.branch(true);
    out.support_a = support_a_.branch(false);
    out.support_b = support_b_.branch(false);
    out.broken = broken_.branch(false);
    out.peak_force = peak_force_, out.peak_displacement = peak_displacement_;
    RunSummary& s = out.summary;
    s = simulation_summary(sim_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                           dt_min_, dt_max_);
    s.max_kinetic_ratio = max_kinetic_ratio_;
    s.peak_force = peak_force_;
    out.final_state = final_state(sim_);
    progress.update(task, 1.0, "done");
    return out;
  }

 private:
  static Scene make_bending_scene(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec,
                                  double& top) {
    if (!specimen.spec.shape.horizontal)
      throw std::invalid_argument("bending needs a horizontal specimen (orientation = \"horizontal\")");
    Scene s = make_scene(specimen, model);
    const Extent e = specimen_extent(s.particles);
    if (spec.span + 2.0 * spec.support_radius() >= specimen.spec.shape.length)
      throw std::invalid_argument(fmt::format("the span {} mm with its supports does not fit under the {} mm specimen",
                                              spec.span * 1e3, specimen.spec.shape.length * 1e3));
    // Supports and punch: cylinders across the specimen (axis y), each just touching the spheres beneath it.
    const double length = 2.0 * e.width;
    const double xa = e.x_mid - 0.5 * spec.span, xb = e.x_mid + 0.5 * spec.span;
    const Particles& p = s.particles;
    s.walls.push_back(Wall::cylinder("support_a", Vec3(xa, 0, touching_axis_height(p, xa, spec.support_radius(), true)),
                                     Vec3::UnitY(), spec.support_radius(), length));
    s.walls.push_back(Wall::cylinder("support_b", Vec3(xb, 0, touching_axis_height(p, xb, spec.support_radius(), true)),
                                     Vec3::UnitY(), spec.support_radius(), length));
    top = touching_axis_height(p, e.x_mid, spec.punch_radius(), false);
    s.walls.push_back(Wall::cylinder("punch", Vec3(e.x_mid, 0, top), Vec3::UnitY(), spec.punch_radius(), length));
    for (std::size_t k = 0; k < s.walls.size(); ++k) spec.apply(s.walls[k], k == 2, model);
    s.effects.wall_contacts = true;
    return s;
  }

  double displacement() const { return top_ - sim_.scene().walls[2].point.z(); }

  void travel(double v, Progress& progress, std::size_t task) {
    const bool loading = v < 0.0;
    double next_energy = displacement() + (loading ? spec_.energy_every() : -spec_.energy_every());
    const double start = displacement(), ramp = std::max(spec_.ramp_displacement, 1e-12);
    for (;;) {
      const double before = displacement();
      // Speed rising linearly in time over the first `ramp` of travel (v(s) = v sqrt(s / ramp)), so the punch
      // does not strike the specimen and set it ringing.
      const double moved = std::abs(before - start);
      sim_.wall(2).velocity = Vec3(0, 0, v * (moved >= ramp ? 1.0 : std::max(std::sqrt(moved / ramp), 1e-3)));
      sim_.step();
      const double after = displacement();
      const auto& w = sim_.scene().walls;
      const double f = w[2].force.z();  // particles push the punch up
      (loading ? force_ : unload_).add(before, after, f);
      if (loading) {
        support_a_.add(before, after, -w[0].force.z());
        support_b_.add(before, after, -w[1].force.z());
        broken_.add(before, after, double(sim_.count_bonds(BondStatus::broken)));
        if (f > peak_force_) peak_force_ = f, peak_displacement_ = after;
      }
      dt_min_ = std::min(dt_min_, sim_.time_step()), dt_max_ = std::max(dt_max_, sim_.time_step());
      const bool sample = loading ? after >= next_energy : after <= next_energy;
      if (sample) {
        next_energy += loading ? spec_.energy_every() : -spec_.energy_every();
        const Energy e = sim_.energy();
        last_ratio_ = e.elastic() > 0.0 ? e.kinetic() / e.elastic() : 0.0;
        if (loading) max_kinetic_ratio_ = std::max(max_kinetic_ratio_, last_ratio_);
      }
      if (sample || ++steps_unreported_ >= kStepsPerProgressReport) {
        steps_unreported_ = 0;
        const double done = loading ? (spec_.unload ? 0.5 : 1.0) * after / spec_.max_displacement
                                    : 0.5 + 0.5 * (spec_.max_displacement - after) / spec_.max_displacement;
        progress.update(task, done, fmt::format("displacement {:.4f} mm force {:.4g} N Ekin/Eel {:.2g}", after * 1e3,
                                                f, last_ratio_));
      }
      if (loading && after >= spec_.max_displacement) return;
      if (!loading && (after <= 0.0 || (f <= 0.0 && after < peak_displacement_ - 2.0 * spec_.spacing))) return;
    }
  }

  BendingSpec spec_;
  double top_ = 0.0;
  Simulation sim_;
  StrainGridAverager force_, support_a_, support_b_, broken_, unload_;
  double dt_min_ = 0.0, dt_max_ = 0.0, max_kinetic_ratio_ = 0.0, peak_force_ = 0.0, peak_displacement_ = 0.0;
  double last_ratio_ = 0.0;  // the latest energy sample, for the progress line
  int steps_unreported_ = 0;
};
}  // namespace

BendingRun run_bending(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec, Progress& progress,
                       std::size_t task) {
  if (!(spec.max_displacement > 0.0) || !(spec.punch_speed > 0.0))
    throw std::invalid_argument("bending: max_displacement and punch_speed must be > 0");
  BendingProtocol protocol(specimen, model, spec);
  return protocol.run(progress, task);
}

double estimated_steps(const Specimen& specimen, const ModelSpec& model, const BendingSpec& spec) {
  const double dt = BendingProtocol(specimen, model, spec).time_step();
  const double travel = ramped_travel(spec.max_displacement, spec.ramp_displacement);
  return (spec.unload ? 2.0 : 1.0) * travel / (spec.punch_speed * dt);
}

BendingEnsemble run_bending_ensemble(const std::vector<Specimen>& specimens, const ModelSpec& model,
                                     const BendingSpec& spec, Progress& progress, const Ranks& ranks) {
  return run_ensemble<BendingRun>(
      specimens, [&](const Specimen& s, std::size_t task) { return run_bending(s, model, spec, progress, task); },
      ranks);
}

}  // namespace aerobpm
