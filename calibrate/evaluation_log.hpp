#pragma once
// The log of a calibration: every finished evaluation is appended (and flushed to disk) the moment it finishes.
// A restarted calibration reads the log and answers the optimiser's requests for logged parameters from it, so
// it replays the finished part without simulating and continues where the run stopped. The optimiser is
// deterministic and the costs are deterministic functions of the parameters, so the replay is exact.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kernel/ranks.hpp"

namespace aerobpm {

// The stages of a calibration, as logged. Three hold a modulus (Pa) in `cost`: step 1's elastic runs, the check
// of the fitted law, and the window run of each law whose E_b is tied to it (at the reference E_b). The others hold an Eq. 3 cost: the global phase's space-filling design, the simplex, and the
// noise and design points around the start and the optimum, the runs that check the local model's valleys, the
// posterior's runs, and the fine model's runs of space mapping (space_mapping.hpp).
inline constexpr std::array<std::string_view, 3> kModulusStages = {"modulus", "modulus_check", "modulus_law"};
inline constexpr std::string_view kMappingStage = "mapping";
inline constexpr std::array<std::string_view, 7> kCurveStages = {"global", "simplex", "noise",    "uncertainty",
                                                                 "valley", "posterior", kMappingStage};
// One holds the Eq. 3 distance between two simulated curves: the optimum's and one of its noise realisations'
// (the replicate level, objective.hpp). It is no cost of the measured curve, so no cost is looked up there.
inline constexpr std::string_view kReplicateStage = "replicate";
bool is_curve_stage(std::string_view stage);

struct Evaluation {
  std::string stage;            // one of kModulusStages, kCurveStages or kReplicateStage
  int index = 0;                // 1-based within its stage
  std::vector<double> params;   // E_b and every law parameter, in the log's column order
  double cost = 0.0;            // Eq. 3 cost (curve stages), or the simulated modulus in Pa (modulus stages)
  double cost_load = 0.0, cost_unload = 0.0;
  double wall_seconds = 0.0;
};

// A file the costs depend on (a specimen file, the measured curve), recorded in the log's header lines with the
// SHA-256 of its bytes, so that a log whose file has changed since is refused naming that file.
struct LogInput {
  std::string role;  // e.g. "specimen", "measured_curve"
  std::string path;
  std::string sha256;
};

class EvaluationLog {
 public:
  // Opens (or creates) the log at path. An existing log must carry the same fingerprint (a hash of everything
  // that determines the costs) and parameter names, and its inputs their recorded SHA-256, else
  // std::runtime_error says why and how to start anew.
  // Over several ranks the root alone opens and writes the file; every rank holds the same entries (the root's
  // reading of the file) and appends to them in memory, so that all replay the same evaluations.
  EvaluationLog(std::string path, std::string fingerprint, std::vector<std::string> parameter_names,
                std::vector<LogInput> inputs = {}, const Ranks& ranks = Ranks::single());

  // A finished evaluation of `stage` at exactly these parameters, if logged (counted as replayed).
  std::optional<Evaluation> find(const std::string& stage, const std::vector<double>& params) const;
  bool contains(const std::string& stage, const std::vector<double>& params) const;
  int count(const std::string& stage) const;  // the rows of that stage so far
  // Writes one line and flushes it to disk (the root), then holds it (every rank).
  void append(const Evaluation& e);

  const std::vector<Evaluation>& entries() const { return entries_; }
  std::size_t replayed() const { return replayed_; }
  const std::string& path() const { return path_; }

 private:
  // The file's complete lines (the root), after creating it with its header lines if missing and cutting a torn
  // last line.
  std::string open_file() const;
  const Ranks* ranks_;
  std::string path_, fingerprint_;
  std::vector<std::string> names_;
  std::vector<LogInput> inputs_;
  std::vector<Evaluation> entries_;
  std::map<std::pair<std::string, std::vector<double>>, std::size_t> index_;
  std::map<std::string, int> counts_;
  mutable std::size_t replayed_ = 0;
};

// The evaluations logged in `text`, the content of a log file (named `path` in errors), with the constructor's
// checks: every input's SHA-256, the fingerprint and the parameter names must match, an edited row is refused, a
// row cut short is skipped. `complete` (if given) receives the length of text up to its last complete line: a torn last line,
// without its newline, is not part of it.
std::vector<Evaluation> parse_evaluation_log(const std::string& text, const std::string& path,
                                             const std::string& fingerprint,
                                             const std::vector<std::string>& parameter_names,
                                             std::size_t* complete = nullptr,
                                             const std::vector<LogInput>& inputs = {});

// FNV-1a 64-bit hash as 16 hex digits (to fingerprint configs and data files).
std::string fingerprint(const std::string& text);

}  // namespace aerobpm
