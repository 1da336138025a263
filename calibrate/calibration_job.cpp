#include "calibrate/calibration_job.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <optional>
#include <fstream>
#include <sstream>

#include "experiments/compression_config.hpp"
#include "experiments/run_log.hpp"
#include "experiments/warnings.hpp"
#include "io/toml_document.hpp"
#include "io/folder_lock.hpp"
#include "io/sha256.hpp"

namespace aerobpm {

namespace {
std::string file_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Nelder-Mead evaluates the n + 1 vertices of its first simplex before it moves: a budget that does not go beyond
// them cannot improve on the start.
void check_evaluation_budget(const ConfigTable& t, const CalibrationSpec& spec) {
  const int n = int(spec.fit.size()), minimum = n + 2;
  if (spec.max_evaluations > 0 && spec.max_evaluations < minimum)
    t.fail("max_evaluations",
           fmt::format("{} is too small for {} fitted parameters: the first simplex alone takes {} evaluations; give "
                       "at least {} (or 0 for the default of 200 per parameter)",
                       spec.max_evaluations, n, n + 1, minimum));
}

// The coarse model of space mapping: its specimens made, its punch speed checked on them.
std::shared_ptr<const CoarseModel> coarse_model(const CalibrationJob& job, const CalibrationProblem& fine) {
  const ConfigTable& root = job.config.root;
  auto coarse = std::make_shared<CoarseModel>();
  coarse->spec = job.space_mapping->spec;
  coarse->specimens = make_specimens_logged(job.space_mapping->specimens);
  coarse->compression = fine.compression;
  coarse->compression.punch_speed = coarse->spec.punch_speed;
  check_punch_speed(root, coarse->specimens, fine.model, coarse->compression,
                    root.table("calibration").table("space_mapping").where("punch_speed_mm_s"));
  coarse->log_folder = (std::filesystem::path(job.config.output.directory) / kSpaceMappingFolder).string();
  coarse->fingerprint = calibration_fingerprint(job);
  coarse->columns = log_columns(fine.model.bond_law);
  return coarse;
}
}  // namespace

void check_covers_curve(const ConfigTable& root, const CompressionSpec& c, const MeasuredCurve& m) {
  const double largest = m.curve.load.strain.back();
  if (c.max_strain + 0.5 * c.strain_spacing < largest)
    root.table("compression")
        .fail("max_strain", fmt::format("{} is below the largest strain {} of the measured curve {}: the simulated "
                                        "test would turn back before the end of the curve it is compared with",
                                        c.max_strain, largest, m.path));
}

std::string CalibrationJob::log_path() const {
  return (std::filesystem::path(config.output.directory) / "log.csv").string();
}

CalibrationJob read_calibration_job(const std::string& path, const CalibrationOverrides& o) {
  return read_calibration_job(ConfigTable::load(path), path, folder_of(path), o);
}

CalibrationJob read_calibration_job(ConfigTable root_table, const std::string& path, const std::string& base_dir,
                                    const CalibrationOverrides& o) {
  CalibrationJob job{read_experiment_config(std::move(root_table), path, base_dir, {o.start_model, o.output}),
                     {}, {}, {}, {}, {}, {}, o.restart, {}};
  const ConfigTable& root = job.config.root;
  job.compression = read_compression_spec(root);
  job.calibration = read_calibration_config(root, job.config.model.bond_law, job.config.base_dir);
  if (o.initial_step)
    job.calibration.spec.initial_step =
        option_value(declared(calibration_params(), "initial_step"), *o.initial_step, "--initial-step");
  check_evaluation_budget(root.table("calibration"), job.calibration.spec);
  // A test without unloading ([compression] unload = false) is fitted to the loading branch alone: a curve
  // measured in loading only needs no unloading branch, and one that has it is compared over its loading part.
  job.measured = read_measured_curve(job.calibration.measured_curve,
                                     job.compression.unload ? RequiredBranches::both : RequiredBranches::loading);
  if (!job.compression.unload) job.measured.curve.unload = {};
  check_covers_curve(root, job.compression, job.measured);
  job.joint = read_joint_curves(root.table("calibration"), job.config.base_dir, job.measured, job.compression,
                                job.calibration.spec.cost_grid);
  job.space_mapping = read_space_mapping(root.table("calibration"), job.config.base_dir);
  root.finish();
  if (!o.start_model.empty()) job.start_model_text = file_text(o.start_model);
  for (const std::string& f : job.config.specimens.files) job.inputs.push_back({"specimen", f, sha256_file(f)});
  job.inputs.push_back({"measured_curve", job.calibration.measured_curve, sha256_file(job.calibration.measured_curve)});
  if (!job.joint.power_law.data.empty())
    job.inputs.push_back({"power_law_data", job.joint.power_law.data, sha256_file(job.joint.power_law.data)});
  for (const JointCurve& j : job.joint.curves) {
    job.inputs.push_back({"joint_curve", j.measured.path, sha256_file(j.measured.path)});
    if (!j.source.config_path.empty())
      job.inputs.push_back({"joint_specimen_config", j.source.config_path, sha256_file(j.source.config_path)});
    for (const std::string& f : j.source.files) job.inputs.push_back({"joint_specimen", f, sha256_file(f)});
  }
  if (job.space_mapping) {  // the coarse model's specimens: its costs depend on them
    const SpecimenSource& s = job.space_mapping->specimens;
    if (!s.config_path.empty())
      job.inputs.push_back({"coarse_specimen_config", s.config_path, sha256_file(s.config_path)});
    for (const std::string& f : s.files) job.inputs.push_back({"coarse_specimen", f, sha256_file(f)});
  }
  return job;
}

std::string calibration_fingerprint(const CalibrationJob& job) {
  // The stop criteria do not change any cost, only where the simplex stops: without them in the fingerprint, a
  // calibration stopped by its budget continues, exactly, when the budget is raised (or more restarts allowed:
  // the evaluations with fewer restarts are the first ones of those with more).
  TomlDocument config = TomlDocument::parse(job.config.root.text(), job.config.path);
  for (const char* key : {"max_evaluations", "xtol_rel", "ftol_rel", "restarts"}) config.erase("calibration", key);
  // Space mapping's steps are those of a run with fewer, and its refinement is a search with a budget.
  for (const char* key : {"max_iterations", "xtol_rel", "refine_evaluations"})
    config.erase("calibration.space_mapping", key);
  config.erase("compression", "max_steps");  // only whether a run may start, not what it computes
  config.erase_if_empty("compression");
  std::string inputs;
  for (const LogInput& in : job.inputs) inputs += in.path + " " + in.sha256 + "\n";
  return fingerprint(config.text() + inputs + job.config.specimens.config_text + AEROBPM_VERSION + job.start_model_text +
                     fmt::format("{}", job.calibration.spec.initial_step));
}

CalibrationJobResult run_calibration_job(const CalibrationJob& job, const Ranks& ranks) {
  const ExperimentConfig& c = job.config;
  std::optional<FolderLock> lock;
  const WarningRecorder warnings;
  const std::string log_path = job.log_path();
  ranks.on_root([&] {
    lock.emplace(c.output.directory, "aerobpm calibrate " + c.path);
    if (job.restart) {
      std::filesystem::remove(log_path);
      std::filesystem::remove_all(std::filesystem::path(c.output.directory) / kSpaceMappingFolder);
    }
  });
  CalibrationProblem problem{job.measured, {}, c.model, job.compression, {}, {}, {}};
  const CalibrationSpec& spec = job.calibration.spec;
  const std::vector<std::string> columns = log_columns(problem.model.bond_law);
  EvaluationLog log(log_path, calibration_fingerprint(job), columns, job.inputs, ranks);
  if (!log.entries().empty())
    spdlog::info("resuming from {} ({} finished evaluations)", log_path, log.entries().size());

  log_model(problem.model);
  problem.specimens = make_specimens_logged(c.specimens);
  check_punch_speed(c.root, problem.specimens, problem.model, problem.compression);
  JointCurves joint = job.joint;
  make_joint_specimens(joint, c.root.table("calibration"), problem.model);
  for (JointCurve& j : joint.curves) j.compression.unstable_retries = spec.unstable_retries;
  problem.joint = std::move(joint.curves);
  if (job.space_mapping) problem.coarse = coarse_model(job, problem);
  for (const JointCurve& j : problem.joint)
    spdlog::info("jointly with {} ({}, {:.4g} kg/m^3: moduli x {:.4g}; weight {}, its distance x {:.4g})",
                 j.measured.path, j.experiment == CurveExperiment::bending ? "bending" : "compression", j.density,
                 j.modulus_ratio, j.weight, j.scale);
  spdlog::info("calibrating against {} with {} specimen(s); punch {} mm/s; simplex over {} parameter(s)",
               job.calibration.measured_curve, problem.specimens.size(), problem.compression.punch_speed * 1e3,
               spec.fit.size());
  CalibrationJobResult out;
  out.result = calibrate(problem, spec, log, ranks);
  for (std::size_t k = 0; k < problem.joint.size() && k < out.result.fitted_joint.size(); ++k) {
    const JointCurve& j = problem.joint[k];
    out.joint.push_back({j.name, j.experiment == CurveExperiment::bending ? "bending" : "compression", j.measured.path,
                         j.density, j.modulus_ratio, j.weight, j.scale,
                         curve_distance(j.measured.curve, out.result.fitted_joint[k], spec.cost_grid),
                         out.result.fitted_joint[k]});
  }
  out.history = log.entries();
  out.parameters = columns;
  ranks.on_root([&] {
    out.files = write_calibration_outputs(c.output.directory, out.result, problem, log, c.path, c.root.text(),
                                          c.specimens.seeds, warnings.messages());
  });
  return out;
}

}  // namespace aerobpm
