#include "calibrate/fidelity_study.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "calibrate/cost.hpp"
#include "calibrate/measured_curve.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/outputs.hpp"
#include "experiments/specimen_source.hpp"
#include "experiments/subprocess.hpp"
#include "io/config.hpp"
#include "io/toml_document.hpp"
#include "io/folder_lock.hpp"
#include "specimen/specimen_config.hpp"

namespace aerobpm {

namespace {
namespace fs = std::filesystem;

// A setting's key stands for a key of its child's configs and takes that key's range (kept in config units).
ParamSpec child_range(const ParamSpec& child, std::string_view key, std::string_view meaning) {
  return {key, 1.0, child.min, child.max, meaning};
}

// The [study] keys that are not single numbers.
constexpr KeyDoc kBase{"base", "path", "the compression config whose runs are varied (its model and protocol)"};
constexpr KeyDoc kFullScale{"full_scale_specimen", "path",
                            "the full-scale specimen config, coarse-grained to each setting's particle count"};
constexpr KeyDoc kDirectory{"directory", "path", "the output folder (-o wins)"};
constexpr const char* kDefaultDirectory = "results/study";

// The grid, one factor at a time around the baseline: a list of values of a setting's key, a setting per value.
struct GridList {
  std::string_view key, setting;  // the list's key in [study], the setting key its values are
};
constexpr std::array<GridList, 4> kGrid{{{"particles", "particles"},
                                         {"speeds_mm_s", "speed_mm_s"},
                                         {"time_step_safety", "time_step_safety"},
                                         {"specimens", "specimens"}}};

// A list's values are checked against its setting key's range.
ParamSpec list_spec(const GridList& g) {
  ParamSpec s = declared(study_setting_params(), g.setting);
  s.key = g.key;
  return s;
}

KeyRow grid_row(const GridList& g) {
  const ParamSpec s = list_spec(g);
  return {fmt::format("`{}`", g.key), "none", fmt::format("values in [{}, {}]", s.min, s.max),
          fmt::format("a setting per value of {}, its other keys the baseline's", g.setting)};
}

StudySetting read_setting(const ConfigTable& t, StudySetting s) {
  t.read(study_setting_params(), s);
  return s;
}

void add_grid(const ConfigTable& t, const StudySetting& baseline, std::vector<StudySetting>& out) {
  for (const GridList& g : kGrid) {
    const Field<StudySetting>& field = declared_field(study_setting_params(), g.setting);
    for (double v : t.read_values(list_spec(g))) {
      StudySetting s = baseline;
      set_si(field, s, v);
      out.push_back(s);
    }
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

// The cells of a line of study.csv.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ls(line);
  for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
  return f;
}

// Where a finished setting's name and cost are, from the header's names.
struct CostColumns {
  std::size_t setting, wall, memory;
  std::size_t needed() const { return std::max({setting, wall, memory}) + 1; }
};
std::optional<CostColumns> cost_columns(const std::vector<std::string>& header) {
  const auto at = [&](std::string_view name) {
    return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const CostColumns c{at("setting"), at("wall_seconds"), at("peak_memory_MB")};
  if (c.needed() > header.size()) return std::nullopt;  // a header without one of them
  return c;
}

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

Fields<StudySetting> study_setting_params() {
  static const std::array<Field<StudySetting>, 5> fields{{
      {child_range(declared(coarse_graining_params(), "target_particles"), "particles",
                   "about this many particles: the full-scale specimen coarse-grained ([coarse_graining] "
                   "target_particles)"),
       &StudySetting::particles},
      {child_range(declared(compression_params(), "punch_speed_mm_s"), "speed_mm_s",
                   "punch speed ([compression] punch_speed_mm_s)"),
       &StudySetting::speed_mm_s},
      {child_range(declared(Fields<SolverSettings>(SolverSettings::fields), "time_step_safety"), "time_step_safety",
                   "fraction of the stable time step bound ([solver] time_step_safety)"),
       &StudySetting::time_step_safety},
      {{"specimens", 1.0, 1, 1000, "specimens averaged: seeds 1 to this"}, &StudySetting::specimens},
      {flag("loading_only", "the loading branch alone ([compression] unload = false)"), &StudySetting::loading_only},
  }};
  return fields;
}

std::string describe_study_keys() {
  std::vector<KeyRow> rows = {key_row(kBase, "(required)"), key_row(kFullScale, "(required)"),
                              key_row(kDirectory, kDefaultDirectory)};
  for (const GridList& g : kGrid) rows.push_back(grid_row(g));
  return "[study]\n" + key_table(rows) +
         "\n[study.baseline]; [study.reference] and each [[study.extra]] take the baseline's value of a key they "
         "leave out\n" + describe(study_setting_params());
}

StudyConfig read_study_config(const std::string& path, const std::string& output) {
  const ConfigTable root = ConfigTable::load(path);
  const std::string base = folder_of(path);
  const ConfigTable t = root.table("study");
  StudyConfig c;
  c.base_config = resolve_path(base, t.string(kBase.key));
  c.specimen_config = resolve_path(base, t.string(kFullScale.key));
  const std::string directory = t.string(kDirectory.key, kDefaultDirectory);  // read even when -o overrides it
  c.output = output.empty() ? directory : output;
  c.baseline = read_setting(t.table("baseline"), StudySetting{});
  c.reference = read_setting(t.table("reference"), c.baseline);
  std::vector<StudySetting> grid = {c.baseline};
  add_grid(t, c.baseline, grid);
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
  std::optional<CostColumns> columns;
  std::stringstream in(csv_text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = cells(line);
    if (!columns) {  // the first line that is no comment names the columns
      columns = cost_columns(f);
      if (!columns) return done;
      continue;
    }
    if (f.size() < columns->needed()) continue;
    try {
      const StudyCost cost{std::stod(f[columns->wall]), std::stod(f[columns->memory])};
      done[f[columns->setting]] = cost;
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
