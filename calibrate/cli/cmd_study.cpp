// aerobpm study CONFIG: what accuracy costs in time (docs/fidelity.md). Runs the load/unload compression of a base
// config over fidelity settings (particle count by coarse graining, punch speed, time-step safety, number of
// averaged specimens), each as a child process `aerobpm compress` so that its wall time and peak memory are its
// own; then compares every curve with the highest-fidelity reference. Finished settings are kept in study.csv:
// the same command after an interruption continues with the rest.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "calibrate/cli/commands.hpp"
#include "experiments/outputs.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm::cli {

namespace {
namespace fs = std::filesystem;

struct Setting {
  long particles = 1000;
  double speed_mm_s = 2000.0, safety = 0.8;
  long specimens = 1;
  bool loading_only = false;
  std::string name() const {
    return fmt::format("n{}_v{:g}_s{:g}_k{}{}", particles, speed_mm_s, safety, specimens, loading_only ? "_load" : "");
  }
};

struct StudyConfig {
  std::string base_config, specimen_config, output;
  Setting baseline, reference;
  std::vector<Setting> settings;
};

Setting read_setting(const ConfigTable& t, Setting s) {
  s.particles = t.integer("particles", s.particles);
  s.speed_mm_s = t.number("speed_mm_s", s.speed_mm_s);
  s.safety = t.number("time_step_safety", s.safety);
  s.specimens = t.integer("specimens", s.specimens);
  s.loading_only = t.boolean("loading_only", s.loading_only);
  return s;
}

// The grid: one factor at a time around the baseline, plus extra settings listed explicitly.
StudyConfig read_study(const std::string& path, const std::string& output) {
  const ConfigTable root = ConfigTable::load(path);
  const std::string base = folder_of(path);
  const ConfigTable t = root.table("study");
  StudyConfig c;
  c.base_config = resolve_path(base, t.string("base"));
  c.specimen_config = resolve_path(base, t.string("full_scale_specimen"));
  const std::string directory = t.string("directory", "results/study");  // read even when -o overrides it
  c.output = output.empty() ? directory : output;
  c.baseline = read_setting(t.table("baseline"), Setting{});
  c.reference = read_setting(t.table("reference"), c.baseline);
  auto vary = [&](const char* key, auto member) {
    if (!t.has(key)) return;
    for (double v : t.numbers(key)) {
      Setting s = c.baseline;
      s.*member = static_cast<std::remove_reference_t<decltype(s.*member)>>(v);
      c.settings.push_back(s);
    }
  };
  vary("particles", &Setting::particles);
  vary("speeds_mm_s", &Setting::speed_mm_s);
  vary("time_step_safety", &Setting::safety);
  vary("specimens", &Setting::specimens);
  for (const ConfigTable& e : t.tables("extra")) c.settings.push_back(read_setting(e, c.baseline));
  root.finish();
  // The reference first (every error is measured against it), then the baseline and the grid, without duplicates.
  std::vector<Setting> all = {c.reference};
  c.settings.insert(c.settings.begin(), c.baseline);
  for (const auto& s : c.settings)
    if (std::none_of(all.begin(), all.end(), [&](const Setting& o) { return o.name() == s.name(); })) all.push_back(s);
  c.settings = all;
  return c;
}

std::string file_text(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The base config with this setting's specimen, speed, safety, seeds and output.
std::string setting_config(const StudyConfig& c, const Setting& s, const std::string& dir) {
  const std::string spec = fmt::format("{}/specimen.toml", dir);
  std::string specimen = file_text(c.specimen_config);
  specimen += fmt::format("\n[coarse_graining]\ntarget_particles = {}\n", s.particles);
  write_text_file(spec, specimen);
  std::string seeds;
  for (long k = 1; k <= s.specimens; ++k) seeds += fmt::format("{}{}", k > 1 ? ", " : "", k);
  std::string text = file_text(c.base_config);
  // Later tables of the same name would be a TOML error, so the varied keys are replaced line by line.
  std::stringstream in(text), out;
  std::string table;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '[') table = line;
    const auto key = line.substr(0, line.find('='));
    auto is = [&](const char* k) { return key.find(k) == 0 && key.substr(std::string(k).size()).find_first_not_of(' ') == std::string::npos; };
    if (table == "[specimen]" && (is("config") || is("seeds") || is("files"))) continue;
    if (table == "[compression]" && (is("punch_speed_mm_s") || is("unload"))) continue;
    if (table == "[solver]" && is("time_step_safety")) continue;
    if (table == "[output]") continue;
    if (line == "[output]") continue;
    out << line << "\n";
    if (line == "[specimen]") out << fmt::format("config = \"{}\"\nseeds = [{}]\n", fs::absolute(spec).string(), seeds);
    if (line == "[compression]")
      out << fmt::format("punch_speed_mm_s = {}\nunload = {}\n", s.speed_mm_s, s.loading_only ? "false" : "true");
    if (line == "[solver]") out << fmt::format("time_step_safety = {}\n", s.safety);
  }
  std::string result = out.str();
  if (result.find("\n[solver]") == std::string::npos)
    result += fmt::format("\n[solver]\ntime_step_safety = {}\n", s.safety);
  return result;
}

struct Outcome {
  double wall_seconds = 0.0, peak_mb = 0.0, error = 0.0, error_load = 0.0;
};

Outcome run_setting(const std::string& aerobpm, const StudyConfig& c, const Setting& s) {
  const std::string dir = fs::absolute(fs::path(c.output) / s.name()).string();
  fs::create_directories(dir);
  const std::string cfg = dir + "/compress.toml";
  write_text_file(cfg, setting_config(c, s, dir));
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string log = dir + "/compress.log";
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    execl(aerobpm.c_str(), aerobpm.c_str(), "compress", cfg.c_str(), "-o", dir.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  Outcome o;
  o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.peak_mb = double(usage.ru_maxrss) / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format("setting {} failed; see {}/compress.log", s.name(), dir));
  return o;
}

// Finished settings of an earlier run of the study: name -> (wall seconds, peak MB).
std::map<std::string, std::pair<double, double>> read_finished(const std::string& path) {
  std::map<std::string, std::pair<double, double>> done;
  if (!fs::exists(path)) return done;
  std::stringstream in(file_text(path));
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("setting,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (f.size() >= 8) done[f[0]] = {std::stod(f[6]), std::stod(f[7])};
  }
  return done;
}

std::string row(const Setting& s, double wall, double mb) {
  return fmt::format("{},{},{},{},{},{},{:.2f},{:.1f}", s.name(), s.particles, s.speed_mm_s, s.safety, s.specimens,
                     s.loading_only ? 1 : 0, wall, mb);
}

const char* kHeader =
    "setting,particles,speed_mm_s,time_step_safety,specimens,loading_only,wall_seconds,peak_memory_MB,"
    "relative_error,relative_error_load\n";

// The simulated curve of a finished setting (loading-only settings have no unloading branch).
Curve setting_curve(const StudyConfig& c, const Setting& s) {
  const auto branches = s.loading_only ? RequiredBranches::loading : RequiredBranches::both;
  return read_measured_curve((fs::path(c.output) / s.name() / "compression.csv").string(), branches).curve;
}

// The table of the finished settings, with their errors against the reference (the first setting: both
// branches, and the loading branch alone), and its plot. Written after every setting, so a long study shows its
// results as they arrive and a stopped one keeps them.
void write_report(const StudyConfig& c, const std::map<std::string, std::pair<double, double>>& done) {
  const std::string table = (fs::path(c.output) / "study.csv").string();
  const Setting& ref = c.settings.front();
  std::vector<Setting> finished;
  for (const Setting& s : c.settings)
    if (done.count(s.name())) finished.push_back(s);
  std::string text = fmt::format("# aerobpm fidelity study; {} of {} settings finished; reference {}; baseline {}\n",
                                 finished.size(), c.settings.size(), ref.name(), c.baseline.name());
  text += kHeader;
  if (!done.count(ref.name())) {  // no errors without the reference curve
    for (const Setting& s : finished) text += row(s, done.at(s.name()).first, done.at(s.name()).second) + ",,\n";
    write_text_file(table, text);
    return;
  }
  const Curve reference = setting_curve(c, ref);
  Curve reference_load = reference;
  reference_load.unload = CurveBranch{};
  const double area = curve_area(reference), area_load = curve_area(reference_load);
  for (const Setting& s : finished) {
    const CostTerms t = curve_distance(reference, setting_curve(c, s));
    const double load = t.load / area_load;
    const double both = s.loading_only ? load : t.total() / area;
    text += row(s, done.at(s.name()).first, done.at(s.name()).second) + fmt::format(",{:.6g},{:.6g}\n", both, load);
    spdlog::info("  {}: error {:.3f} % (loading branch {:.3f} %)", s.name(), 100 * both, 100 * load);
  }
  write_text_file(table, text);
  const std::string script = std::string(AEROBPM_SOURCE_DIR) + "/scripts/plot_study.py";
  if (std::system(fmt::format("/usr/bin/python3 '{}' '{}' '{}' 2>&1", script, table, c.output).c_str()) != 0)
    spdlog::warn("no study plot written");
  spdlog::info("wrote {}, {}/study.md and {}/pareto.png ({} of {} settings)", table, c.output, c.output,
               finished.size(), c.settings.size());
}

// Runs what is missing (unless report_only); after each setting the finished ones are on disk, so an
// interruption loses one at most.
void run_study(const std::string& config, const std::string& output, bool report_only) {
  const StudyConfig c = read_study(config, output);
  fs::create_directories(c.output);
  const std::string aerobpm = fs::read_symlink("/proc/self/exe").string();
  auto done = read_finished((fs::path(c.output) / "study.csv").string());
  bool ran = false;
  for (const Setting& s : c.settings) {
    if (done.count(s.name())) {
      spdlog::info("study: {} done earlier ({:.1f} s)", s.name(), done[s.name()].first);
      continue;
    }
    if (report_only) {
      spdlog::info("study: {} not run yet", s.name());
      continue;
    }
    spdlog::info("study: running {} ...", s.name());
    const Outcome o = run_setting(aerobpm, c, s);
    done[s.name()] = {o.wall_seconds, o.peak_mb};
    spdlog::info("study: {} took {:.1f} s, {:.0f} MB", s.name(), o.wall_seconds, o.peak_mb);
    write_report(c, done);
    ran = true;
  }
  if (!ran) write_report(c, done);  // nothing new: the table of what is there
}
}  // namespace

void add_study_command(CLI::App& app) {
  struct Options {
    std::string config, output;
    bool report_only = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "The fidelity study: runs the compression of the [study] base config over particle counts (coarse "
      "graining), punch speeds, time-step safety factors and numbers of averaged specimens (one factor at a time "
      "around a baseline, plus [[study.extra]] settings), each as a child process; records wall time, peak "
      "memory and the Eq. 3 distance to the highest-fidelity reference curve (relative to its area). Resumes from "
      "study.csv. Writes study.csv, study.md and pareto.png (error against wall time with the Pareto front).");
  cmd->add_option("CONFIG", opt->config, "study config (TOML), e.g. configs/study/reduced.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output folder (default: [study] directory)");
  cmd->add_flag("--report", opt->report_only,
                "run nothing: write the table and plot of the settings finished so far (e.g. of a study still running)");
  cmd->callback([opt] { run_study(opt->config, opt->output, opt->report_only); });
}

}  // namespace aerobpm::cli
