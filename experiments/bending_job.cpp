#include "experiments/bending_job.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "experiments/bending_config.hpp"
#include "experiments/run_log.hpp"
#include "io/folder_lock.hpp"

namespace aerobpm {

BendingJob read_bending_job(const std::string& path, const ExperimentOverrides& overrides) {
  return read_bending_job(read_experiment_config(path, overrides));
}

BendingJob read_bending_job(ExperimentConfig config) {
  BendingJob job{std::move(config), {}};
  job.spec = read_bending_spec(job.config.root);
  job.config.root.finish();
  return job;
}

std::string support_forces_csv(const BendingEnsemble& e) {
  std::string s = "# three-point bending: mean over specimens of the upward force on each support and of the number "
                  "of broken bonds\ndisplacement_mm,punch_force_N,support_a_N,support_b_N,broken_bonds\n";
  if (e.runs.empty()) return s;
  const auto& ref = e.runs.front();
  std::size_t n = ref.curve.load.size();
  for (const auto& r : e.runs) n = std::min({n, r.curve.load.size(), r.support_a.size(), r.support_b.size(), r.broken.size()});
  const double k = double(e.runs.size());
  for (std::size_t i = 0; i < n; ++i) {
    double f = 0, a = 0, b = 0, nb = 0;
    for (const auto& r : e.runs)
      f += r.curve.load.stress[i] / k, a += r.support_a.stress[i] / k, b += r.support_b.stress[i] / k,
          nb += r.broken.stress[i] / k;
    s += fmt::format("{:.6g},{:.8g},{:.8g},{:.8g},{:.6g}\n", ref.curve.load.strain[i] * 1e3, f, a, b, nb);
  }
  return s;
}

BendingJobResult run_bending_job(const BendingJob& job, const Ranks& ranks) {
  const ExperimentConfig& c = job.config;
  const BendingSpec& spec = job.spec;
  std::optional<FolderLock> lock;
  ranks.on_root([&] { lock.emplace(c.output.directory, "aerobpm bend " + c.path); });
  log_model(c.model);
  spdlog::info("three-point bending: span {:.6g} mm, supports and punch {:.6g} / {:.6g} mm, punch {:.6g} mm/s to {:.6g} mm",
               spec.span * 1e3, 2e3 * spec.support_radius(), 2e3 * spec.punch_radius(), spec.punch_speed * 1e3,
               spec.max_displacement * 1e3);
  const std::vector<Specimen> specimens = make_specimens_logged(c.specimens);
  check_punch_speed(c.root, specimens, c.model, spec);
  Progress progress("bend", ranks.own_items(specimens.size()).size());
  BendingJobResult out{run_bending_ensemble(specimens, c.model, spec, progress, ranks), {}, {}};
  progress.finish();
  for (const auto& r : out.run.runs) {
    log_summary(r.summary);
    spdlog::info("  peak force {:.4g} N at {:.3f} mm; {} bonds broken", r.peak_force, r.peak_displacement * 1e3,
                 r.summary.bonds_broken);
  }
  log_ensemble_time(out.run, ranks);
  ranks.on_root([&] {
    const CurveColumns columns{"displacement_mm", "force_N", "force_std_N", 1e3, 1.0};
    OutputSet set;
    out.paths = write_results(set, c.output.directory, "bending", out.run.mean, out.run.runs,
                              {"three-point bending", c.root.text(), c.specimens.seeds, {}}, columns);
    out.supports_csv = (std::filesystem::path(c.output.directory) / "supports.csv").string();
    set.write(out.supports_csv, support_forces_csv(out.run));
    std::vector<std::pair<std::string, std::string>> series = {{"simulated (mean of specimens)", out.paths.csv}};
    if (!c.output.measured_curve.empty()) series.insert(series.begin(), {"measured", c.output.measured_curve});
    plot_curves(set, out.paths.png, series, "three-point bending",
                {"--xlabel", "punch displacement [mm]", "--ylabel", "force [N]"});
    set.commit();
  });
  return out;
}

}  // namespace aerobpm
