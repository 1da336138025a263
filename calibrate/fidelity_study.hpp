#pragma once
// The fidelity study (docs/fidelity.md): what accuracy costs in time. The load/unload compression of a base
// config runs over fidelity settings (particle count by coarse graining, punch speed, time-step safety, number
// of averaged specimens), each as a child process `aerobpm compress` so that its wall time and peak memory are
// its own; every curve is compared with the highest-fidelity reference. Finished settings are kept in
// study.csv: the same study after an interruption continues with the rest. The keys: describe_study_keys().
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "io/config.hpp"
#include "kernel/ranks.hpp"

namespace aerobpm {

struct StudySetting {
  long particles = 1000;
  double speed_mm_s = 2000.0, time_step_safety = 0.8;
  long specimens = 1;
  bool loading_only = false;
  std::string name() const;  // e.g. n1000_v2000_s0.8_k1 (unique per setting: the folder and the table key)
  double expected_cost() const;  // relative wall time, to run the long settings first over several ranks
};

// The keys of a setting ([study.baseline], [study.reference], [[study.extra]]), each in the range of the child's
// key it stands for; the grid's lists in [study] take the same ranges.
Fields<StudySetting> study_setting_params();
// The keys of [study] and of its settings, as Markdown (for --help).
std::string describe_study_keys();

struct StudyConfig {
  std::string base_config, specimen_config, output;
  StudySetting baseline, reference;
  std::vector<StudySetting> settings;  // the reference first, then the baseline and the grid, no duplicates
};

// The grid: one factor at a time around the baseline, plus the extra settings. `output` (from -o) wins over
// [study] directory.
StudyConfig read_study_config(const std::string& path, const std::string& output = "");

// The base config with this setting's specimen config (`specimen_path`), seeds 1..K, punch speed, unloading
// and time-step safety, and without its [output] table; and the full-scale specimen config coarse-grained to
// the setting's particle count. Both built as TOML documents, not by editing text.
std::string setting_compression_config(const StudyConfig& c, const StudySetting& s, const std::string& specimen_path);
std::string setting_specimen_config(const StudyConfig& c, const StudySetting& s);

struct StudyCost {
  double wall_seconds = 0.0, peak_memory_mb = 0.0;
};
inline auto wire_fields(StudyCost& c) { return std::tie(c.wall_seconds, c.peak_memory_mb); }
using FinishedSettings = std::map<std::string, StudyCost>;  // setting name -> its cost

// study.csv: a row per finished setting with its error against the reference (the first setting; both
// branches, and the loading branch alone), read back by parse_finished_settings (the columns found by the
// header's names; comments and malformed rows skipped, nothing read without the header).
std::string study_table(const StudyConfig& c, const FinishedSettings& done);
FinishedSettings parse_finished_settings(const std::string& csv_text);

// Runs the missing settings (none with report_only) with the executable `aerobpm`. They are spread over the
// ranks in rounds of R, the longest expected first (the j-th setting of a round on rank j, as a child process of
// that rank); after each round the root rewrites study.csv, study.md and pareto.png, so an interruption loses one
// round at most.
// The settings' folders must be on a file system every rank sees (the root reads their curves).
void run_study(const StudyConfig& c, const std::string& aerobpm, bool report_only,
               const Ranks& ranks = Ranks::single());

}  // namespace aerobpm
