#include "experiments/compression_job.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>

#include "experiments/compression_config.hpp"
#include "experiments/run_log.hpp"
#include "io/folder_lock.hpp"

namespace aerobpm {

CompressionJob read_compression_job(const std::string& path, const ExperimentOverrides& overrides,
                                    std::optional<double> punch_speed_mm_s) {
  return read_compression_job(read_experiment_config(path, overrides), punch_speed_mm_s);
}

CompressionJob read_compression_job(ExperimentConfig config, std::optional<double> punch_speed_mm_s) {
  CompressionJob job{std::move(config), {}, {}};
  job.spec = read_compression_spec(job.config.root);
  job.config.root.finish();
  if (punch_speed_mm_s) {
    job.speed_option = "--speed";
    job.spec.punch_speed =
        option_value(declared(compression_params(), "punch_speed_mm_s"), *punch_speed_mm_s, job.speed_option);
  }
  return job;
}

CompressionJobResult run_compression_job(const CompressionJob& job, const Ranks& ranks) {
  const ExperimentConfig& c = job.config;
  std::optional<FolderLock> lock;
  ranks.on_root([&] { lock.emplace(c.output.directory, "aerobpm compress " + c.path); });
  log_model(c.model);
  spdlog::info("compression to strain {} at {} mm/s, grid {}", job.spec.max_strain, job.spec.punch_speed * 1e3,
               job.spec.strain_spacing);
  const std::vector<Specimen> specimens = make_specimens_logged(c.specimens);
  check_punch_speed(c.root, specimens, c.model, job.spec, job.speed_option);
  Progress progress("compress", ranks.own_items(specimens.size()).size());
  CompressionJobResult out{run_compression_ensemble(specimens, c.model, job.spec, progress, ranks), {}};
  progress.finish();

  for (const auto& r : out.run.runs) log_summary(r.summary);
  log_ensemble_time(out.run, ranks);
  ranks.on_root([&] {
    OutputSet set;
    out.paths = write_results(set, c.output.directory, "compression", out.run.mean, out.run.runs,
                              {"compression", c.root.text(), c.specimens.seeds, {}});
    std::vector<std::pair<std::string, std::string>> series = {{"simulated (mean of specimens)", out.paths.csv}};
    if (!c.output.measured_curve.empty()) series.insert(series.begin(), {"measured", c.output.measured_curve});
    plot_curves(set, out.paths.png, series,
                fmt::format("uniaxial compression, {}", std::filesystem::path(c.path).stem().string()));
    set.commit();
  });
  return out;
}

}  // namespace aerobpm
