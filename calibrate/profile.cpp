#include "calibrate/profile.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "calibrate/calibration_job.hpp"
#include "calibrate/measured_curve.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/run_log.hpp"
#include "experiments/subprocess.hpp"
#include "io/folder_lock.hpp"

namespace aerobpm {

std::vector<double> default_profile_steps() { return {-0.3, -0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2, 0.3}; }

void check_profile_steps(const ModelSpec& optimum, const std::vector<std::size_t>& fit, const std::vector<double>& steps) {
  for (std::size_t k : fit)
    for (double step : steps) {
      const ParamSpec& p = parameter_spec(optimum.bond_law, k);
      const double v = parameter(optimum.bond_law, k) * (1.0 + step) / p.to_si;
      if (!(v >= p.min && v <= p.max))
        throw std::invalid_argument(fmt::format("--steps: step {} moves {} to {:.6g}, outside its range [{}, {}] ({})",
                                                step, p.key, v, p.min, p.max, p.meaning));
    }
}

std::vector<ProfilePoint> cost_profile(const ModelSpec& optimum, const std::vector<std::size_t>& fit,
                                       const std::vector<double>& steps, const ModelCosts& costs) {
  check_profile_steps(optimum, fit, steps);
  // The distinct models in the order of the points (the optimum at its first step 0), and each point's model.
  std::vector<ModelSpec> models;
  std::vector<std::size_t> model_of;
  std::optional<std::size_t> centre;
  std::vector<ProfilePoint> points;
  for (std::size_t k : fit)
    for (double step : steps) {
      ModelSpec m = optimum;
      set_parameter(m.bond_law, k, parameter(m.bond_law, k) * (1.0 + step));
      const ParamSpec& p = parameter_spec(m.bond_law, k);
      points.push_back({std::string(p.key), step, parameter(m.bond_law, k) / p.to_si, {}});
      if (step == 0.0 && centre) {
        model_of.push_back(*centre);
        continue;
      }
      if (step == 0.0) centre = models.size();
      model_of.push_back(models.size());
      models.push_back(m);
    }
  const std::vector<CostTerms> t = costs(models);
  for (std::size_t j = 0; j < points.size(); ++j) points[j].cost = t[model_of[j]];
  return points;
}

std::vector<ProfilePoint> cost_profile(const ModelSpec& optimum, const std::vector<std::size_t>& fit,
                                       const std::vector<double>& steps, const ModelCost& cost) {
  return cost_profile(optimum, fit, steps, [&](const std::vector<ModelSpec>& models) {
    std::vector<CostTerms> t;
    for (const ModelSpec& m : models) t.push_back(cost(m));
    return t;
  });
}

std::string profile_csv(const std::vector<ProfilePoint>& points, double area, const std::string& around) {
  std::string csv = fmt::format("# cost profile around {}: each parameter x (1 + step), the others fixed\n"
                                "parameter,step,value,cost_MPa,cost_load_MPa,cost_unload_MPa,relative_cost\n",
                                around);
  for (const ProfilePoint& p : points)
    csv += fmt::format("{},{:.3f},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g}\n", p.parameter, p.step, p.value,
                       p.cost.total() * 1e-6, p.cost.load * 1e-6, p.cost.unload * 1e-6, p.cost.total() / area);
  return csv;
}

ProfileJob read_profile_job(const std::string& path, const ExperimentOverrides& overrides, std::vector<double> steps) {
  ProfileJob job{read_experiment_config(path, overrides),
                 overrides.model_file.empty() ? path : overrides.model_file, {}, {}, std::move(steps)};
  const ConfigTable& root = job.config.root;
  job.compression = read_compression_spec(root);
  job.calibration = read_calibration_config(root, job.config.model.bond_law, job.config.base_dir);
  if (const ConfigTable t = root.table("calibration"); t.has("curve"))
    t.fail("curve", "profile computes the cost of the measured curve alone: a joint calibration's curves are not "
                    "profiled (remove the [[calibration.curve]] tables, or profile a config without them)");
  root.finish();
  check_covers_curve(root, job.compression, read_measured_curve(job.calibration.measured_curve));
  check_profile_steps(job.config.model, job.calibration.spec.fit, job.steps);
  return job;
}

ProfileJobResult run_profile_job(const ProfileJob& job, const Ranks& ranks) {
  const ExperimentConfig& c = job.config;
  std::optional<FolderLock> lock;
  ranks.on_root([&] { lock.emplace(c.output.directory, "aerobpm profile " + c.path); });
  const MeasuredCurve measured = read_measured_curve(job.calibration.measured_curve);
  const std::vector<Specimen> specimens = make_specimens_logged(c.specimens);
  check_punch_speed(c.root, specimens, c.model, job.compression);
  log_model(c.model);
  const CalibrationSpec& spec = job.calibration.spec;
  std::optional<Progress> progress;
  const ModelCosts costs = [&](const std::vector<ModelSpec>& models) {
    progress.emplace("profile", ranks.own_items(models.size() * specimens.size()).size());
    std::vector<CostTerms> t;
    for (const EnsembleRun& e : run_compression_ensembles(specimens, models, job.compression, ranks, *progress))
      t.push_back(curve_distance(measured.curve, e.mean, spec.cost_grid));
    progress->finish();
    return t;
  };
  ProfileJobResult out;
  out.points = cost_profile(c.model, spec.fit, job.steps, costs);
  for (const ProfilePoint& p : out.points)
    spdlog::info("{} {:+.0f} %: cost {:.4g} MPa", p.parameter, 100 * p.step, p.cost.total() * 1e-6);
  ranks.on_root([&] {
    const std::filesystem::path dir(c.output.directory);
    out.csv = (dir / "profile.csv").string(), out.png = (dir / "profile.png").string();
    OutputSet set;  // the table and its figure
    set.write(out.csv, profile_csv(out.points, curve_area(measured.curve), job.optimum_file));
    run_python_script("plot_profile.py", {set.staged(out.csv), set.external(out.png)});
    set.commit();
  });
  return out;
}

}  // namespace aerobpm
