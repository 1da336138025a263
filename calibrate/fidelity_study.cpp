#include "calibrate/fidelity_study.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "experiments/outputs.hpp"
#include "experiments/specimen_source.hpp"
#include "experiments/subprocess.hpp"
#include "io/config.hpp"
#include "io/toml_document.hpp"
#include "io/folder_lock.hpp"

namespace aerobpm {

namespace {
namespace fs = std::filesystem;

StudySetting read_setting(const ConfigTable& t, StudySetting s) {
  s.particles = t.integer("particles", s.particles);
  s.speed_mm_s = t.number("speed_mm_s", s.speed_mm_s);
  s.time_step_safety = t.number("time_step_safety", s.time_step_safety);
  s.specimens = t.integer("specimens", s.specimens);
  s.loading_only = t.boolean("loading_only", s.loading_only);
  return s;
}

// One factor at a time around the baseline: a setting per listed value.
template <class T>
void vary(const ConfigTable& t, const char* key, const StudySetting& baseline, T StudySetting::*member,
          std::vector<StudySetting>& out) {
  if (!t.has(key)) return;
  for (double v : t.numbers(key)) {
    StudySetting s = baseline;
    s.*member = static_cast<T>(v);
    out.push_back(s);
  }
}

std::string setting_dir(const StudyConfig& c, const StudySetting& s) {
  return fs::absolute(fs::path(c.output) / s.name()).string();
}

std::string row(const StudySetting& s, const StudyCost& cost) {
  return fmt::format("{},{},{},{},{},{},{:.2f},{:.1f}", s.name(), s.particles, s.speed_mm_s, s.time_step_safety,
                     s.specimens, s.loading_only ? 1 : 0, cost.wall_seconds, cost.peak_memory_mb);
}

constexpr const char* kHeader =
    "setting,particles,speed_mm_s,time_step_safety,specimens,loading_only,wall_seconds,peak_memory_MB,"
    "relative_error,relative_error_load\n";

// The simulated curve of a finished setting (loading-only settings have no unloading branch).
Curve setting_curve(const StudyConfig& c, const StudySetting& s) {
  const auto branches = s.loading_only ? RequiredBranches::loading : RequiredBranches::both;
  return read_measured_curve((fs::path(c.output) / s.name() / "compression.csv").string(), branches).curve;
}

std::string file_text(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

StudyCost run_setting(const std::string& aerobpm, const StudyConfig& c, const StudySetting& s) {
  const std::string dir = setting_dir(c, s);
  fs::create_directories(dir);
  const std::string specimen = dir + "/specimen.toml", config = dir + "/compress.toml";
  write_file_atomically(specimen, setting_specimen_config(c, s));
  write_file_atomically(config, setting_compression_config(c, s, specimen));
  const ProcessResult r = run_process({aerobpm, "compress", config, "-o", dir}, dir + "/compress.log");
  if (!r.ok())
    throw std::runtime_error(fmt::format("study: setting {} failed ({}); see {}/compress.log", s.name(),
                                         r.signal ? fmt::format("signal {}", r.signal) : fmt::format("exit code {}", r.exit_code),
                                         dir));
  return {r.wall_seconds, r.peak_memory_mb};
}

void write_report(const StudyConfig& c, const FinishedSettings& done) {
  const std::string table = (fs::path(c.output) / "study.csv").string();
  write_file_atomically(table, study_table(c, done));
  if (!done.count(c.settings.front().name())) return;  // no errors, no plot without the reference
  run_python_script("plot_study.py", {table, c.output});
  spdlog::info("wrote {}, {}/study.md and {}/pareto.png ({} of {} settings)", table, c.output, c.output, done.size(),
               c.settings.size());
}
}  // namespace

double StudySetting::expected_cost() const {
  // docs/fidelity.md: at a fixed speed the wall time grows as N^(4/3); it is inversely proportional to the speed
  // and the time-step safety, proportional to the specimens, and loading alone is about half the test.
  return std::pow(double(particles), 4.0 / 3.0) * double(specimens) / (speed_mm_s * time_step_safety) *
         (loading_only ? 0.5 : 1.0);
}

std::string StudySetting::name() const {
  return fmt::format("n{}_v{:g}_s{:g}_k{}{}", particles, speed_mm_s, time_step_safety, specimens,
                     loading_only ? "_load" : "");
}

StudyConfig read_study_config(const std::string& path, const std::string& output) {
  const ConfigTable root = ConfigTable::load(path);
  const std::string base = folder_of(path);
  const ConfigTable t = root.table("study");
  StudyConfig c;
  c.base_config = resolve_path(base, t.string("base"));
  c.specimen_config = resolve_path(base, t.string("full_scale_specimen"));
  const std::string directory = t.string("directory", "results/study");  // read even when -o overrides it
  c.output = output.empty() ? directory : output;
  c.baseline = read_setting(t.table("baseline"), StudySetting{});
  c.reference = read_setting(t.table("reference"), c.baseline);
  std::vector<StudySetting> grid = {c.baseline};
  vary(t, "particles", c.baseline, &StudySetting::particles, grid);
  vary(t, "speeds_mm_s", c.baseline, &StudySetting::speed_mm_s, grid);
  vary(t, "time_step_safety", c.baseline, &StudySetting::time_step_safety, grid);
  vary(t, "specimens", c.baseline, &StudySetting::specimens, grid);
  for (const ConfigTable& e : t.tables("extra")) grid.push_back(read_setting(e, c.baseline));
  root.finish();
  // The reference first (every error is measured against it), then the baseline and the grid, without duplicates.
  c.settings = {c.reference};
  for (const auto& s : grid)
    if (std::none_of(c.settings.begin(), c.settings.end(), [&](const StudySetting& o) { return o.name() == s.name(); }))
      c.settings.push_back(s);
  return c;
}

std::string setting_specimen_config(const StudyConfig& c, const StudySetting& s) {
  TomlDocument doc = TomlDocument::load(c.specimen_config);
  doc.erase("coarse_graining", "scale");
  doc.set("coarse_graining", "target_particles", s.particles);
  return doc.text();
}

std::string setting_compression_config(const StudyConfig& c, const StudySetting& s, const std::string& specimen_path) {
  TomlDocument doc = TomlDocument::load(c.base_config);
  doc.erase("specimen", "files");
  doc.set("specimen", "config", fs::absolute(specimen_path).string());
  std::vector<long> seeds;
  for (long k = 1; k <= s.specimens; ++k) seeds.push_back(k);
  doc.set("specimen", "seeds", seeds);
  doc.set("compression", "punch_speed_mm_s", s.speed_mm_s);
  doc.set("compression", "unload", !s.loading_only);
  doc.set("solver", "time_step_safety", s.time_step_safety);
  doc.erase_table("output");
  return doc.text();
}

std::string study_table(const StudyConfig& c, const FinishedSettings& done) {
  const StudySetting& ref = c.settings.front();
  std::vector<StudySetting> finished;
  for (const StudySetting& s : c.settings)
    if (done.count(s.name())) finished.push_back(s);
  std::string text = fmt::format("# aerobpm fidelity study; {} of {} settings finished; reference {}; baseline {}\n",
                                 finished.size(), c.settings.size(), ref.name(), c.baseline.name());
  text += kHeader;
  if (!done.count(ref.name())) {  // no errors without the reference curve
    for (const StudySetting& s : finished) text += row(s, done.at(s.name())) + ",,\n";
    return text;
  }
  const Curve reference = setting_curve(c, ref);
  Curve reference_load = reference;
  reference_load.unload = CurveBranch{};
  const double area = curve_area(reference), area_load = curve_area(reference_load);
  for (const StudySetting& s : finished) {
    const CostTerms t = curve_distance(reference, setting_curve(c, s));
    const double load = t.load / area_load;
    const double both = s.loading_only ? load : t.total() / area;
    text += row(s, done.at(s.name())) + fmt::format(",{:.6g},{:.6g}\n", both, load);
    spdlog::info("  {}: error {:.3f} % (loading branch {:.3f} %)", s.name(), 100 * both, 100 * load);
  }
  return text;
}

FinishedSettings parse_finished_settings(const std::string& csv_text) {
  FinishedSettings done;
  std::stringstream in(csv_text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("setting,", 0) == 0) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (f.size() < 8) continue;
    try {
      const StudyCost cost{std::stod(f[6]), std::stod(f[7])};
      done[f[0]] = cost;
    } catch (const std::exception&) {  // a torn or hand-edited row: that setting runs again
    }
  }
  return done;
}

void run_study(const StudyConfig& c, const std::string& aerobpm, bool report_only, const Ranks& ranks) {
  std::optional<FolderLock> lock;
  const std::string table = (fs::path(c.output) / "study.csv").string();
  // The root's reading of the table is every rank's: they must agree on which settings are missing.
  FinishedSettings done = parse_finished_settings(ranks.from_root([&] {
    lock.emplace(c.output, "aerobpm study");
    return fs::exists(table) ? file_text(table) : std::string();
  }));
  std::vector<StudySetting> missing;
  for (const StudySetting& s : c.settings) {
    if (done.count(s.name()))
      spdlog::info("study: {} done earlier ({:.1f} s)", s.name(), done[s.name()].wall_seconds);
    else if (report_only)
      spdlog::info("study: {} not run yet", s.name());
    else
      missing.push_back(s);
  }
  // A round lasts as long as its longest setting: over several ranks, the longest run first, so that each round
  // holds settings of similar length (the table keeps the config's order whatever the order they ran in).
  if (ranks.size() > 1)
    std::stable_sort(missing.begin(), missing.end(), [](const StudySetting& a, const StudySetting& b) {
      return a.expected_cost() > b.expected_cost();
    });
  const std::size_t round = std::size_t(ranks.size());
  for (std::size_t first = 0; first < missing.size(); first += round) {
    const std::size_t count = std::min(round, missing.size() - first);
    for (std::size_t j = 0; j < count; ++j) spdlog::info("study: running {} ...", missing[first + j].name());
    const std::vector<StudyCost> costs = ranks.map<StudyCost>(
        count, [&](std::size_t j) { return run_setting(aerobpm, c, missing[first + j]); },
        [&](std::size_t j) { return "setting " + missing[first + j].name(); });
    for (std::size_t j = 0; j < count; ++j) {
      const StudySetting& s = missing[first + j];
      done[s.name()] = costs[j];
      spdlog::info("study: {} took {:.1f} s, {:.0f} MB", s.name(), costs[j].wall_seconds, costs[j].peak_memory_mb);
    }
    ranks.on_root([&] { write_report(c, done); });
  }
  if (missing.empty()) ranks.on_root([&] { write_report(c, done); });  // nothing new: the table of what is there
}

}  // namespace aerobpm
