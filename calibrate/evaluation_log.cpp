#include "calibrate/evaluation_log.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"

namespace aerobpm {

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

namespace {
std::string header_line(const std::string& fp) { return "# aerobpm calibration log; fingerprint " + fp; }

// "# input <role> sha256 <hex> <path>": the path last, so that it may hold blanks.
std::string input_line(const LogInput& in) { return fmt::format("# input {} sha256 {} {}", in.role, in.sha256, in.path); }
std::string header_text(const std::string& fp, const std::vector<LogInput>& inputs, const std::vector<std::string>& names);

// An input recorded in the log whose file now has other bytes: the logged costs are of the old file. Checked
// before the fingerprint (which covers the inputs too) so that the message can name the file.
void check_inputs(const std::vector<std::string>& logged, const std::vector<LogInput>& inputs, const std::string& path) {
  for (const LogInput& in : inputs)
    for (const std::string& line : logged) {
      const std::string prefix = fmt::format("# input {} sha256 ", in.role);
      if (!line.starts_with(prefix) || !line.ends_with(" " + in.path) || line == input_line(in)) continue;
      throw std::runtime_error(fmt::format(
          "{}: {} {} has changed since this calibration began (SHA-256 {} in the log, {} now): the logged "
          "evaluations are of the old file. Restore the file, or remove {} (or pass --restart) to start a new "
          "calibration.",
          path, in.role, in.path, line.substr(prefix.size(), 64), in.sha256, path));
    }
}

std::string columns_line(const std::vector<std::string>& names) {
  std::string s = "stage,evaluation";
  for (const auto& n : names) s += "," + n;
  return s + ",cost,cost_load,cost_unload,wall_seconds";
}

std::string header_text(const std::string& fp, const std::vector<LogInput>& inputs, const std::vector<std::string>& names) {
  std::string text = header_line(fp) + "\n";
  for (const LogInput& in : inputs) text += input_line(in) + "\n";
  return text + columns_line(names) + "\n";
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
  return out;
}
// A row that parses but cannot have been written by a calibration (an edited log) is refused, not replayed: the
// simplex would follow costs that no run produced. The total of a simplex row is written as the sum of its two
// parts and read back exactly, so the check is exact.
void check_row(const Evaluation& e, const std::string& path, std::size_t line) {
  const bool curve = is_curve_stage(e.stage) || e.stage == kReplicateStage;
  if (!curve && std::find(kModulusStages.begin(), kModulusStages.end(), e.stage) == kModulusStages.end()) {
    std::string known;
    for (auto s : kModulusStages) known += fmt::format(" {}", s);
    for (auto s : kCurveStages) known += fmt::format(" {}", s);
    known += fmt::format(" {}", kReplicateStage);
    throw InputFileError(fmt::format("{}:{}: stage '{}' is none of{}", path, line, e.stage, known));
  }
  if (curve && e.cost != e.cost_load + e.cost_unload)
    throw InputFileError(fmt::format("{}:{}: cost {} is not the sum of cost_load {} and cost_unload {}: the log "
                                         "was edited. Delete that row (it is then run again) or pass --restart.",
                                         path, line, e.cost, e.cost_load, e.cost_unload));
}
}  // namespace

bool is_curve_stage(std::string_view stage) {
  return std::find(kCurveStages.begin(), kCurveStages.end(), stage) != kCurveStages.end();
}

std::vector<Evaluation> parse_evaluation_log(const std::string& text, const std::string& path,
                                             const std::string& fp, const std::vector<std::string>& names,
                                             std::size_t* complete_out, const std::vector<LogInput>& inputs) {
  std::istringstream in(text);
  std::string line, first;
  std::getline(in, first);
  std::vector<std::string> logged_inputs;
  std::size_t n = 2;
  while (std::getline(in, line) && line.starts_with("# input ")) logged_inputs.push_back(line), ++n;
  check_inputs(logged_inputs, inputs, path);
  if (first != header_line(fp) || logged_inputs.size() != inputs.size())
    throw InputFileError(fmt::format(
        "{}: this log belongs to a different calibration (config, specimens, measured curve, start model or version changed: its first "
        "line is '{}', expected '{}'). Delete it, or pass --restart, to start a new calibration.",
        path, first, header_line(fp)));
  if (line != columns_line(names))
    throw InputFileError(fmt::format("{}: unexpected columns '{}'", path, line));
  // Without its newline the stream has no position to give (tellg below), and a row appended would continue it.
  if (in.eof())
    throw InputFileError(fmt::format("{}: the columns line is cut short (no newline). Delete the log, or pass "
                                         "--restart, to start a new calibration.", path));
  std::vector<Evaluation> entries;
  std::size_t complete = std::size_t(in.tellg());  // bytes up to the last complete line
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a line torn by a kill; dropped below, its evaluation runs again
    complete = std::size_t(in.tellg());
    ++n;
    const auto cells = split(line);
    // A line cut short by a kill is ignored: that evaluation is simply run again.
    if (cells.size() != names.size() + 6) continue;
    Evaluation e;
    try {
      e.stage = cells[0];
      e.index = std::stoi(cells[1]);
      for (std::size_t k = 0; k < names.size(); ++k) e.params.push_back(std::stod(cells[2 + k]));
      e.cost = std::stod(cells[2 + names.size()]);
      e.cost_load = std::stod(cells[3 + names.size()]);
      e.cost_unload = std::stod(cells[4 + names.size()]);
      e.wall_seconds = std::stod(cells[5 + names.size()]);
    } catch (const std::exception&) {
      continue;
    }
    check_row(e, path, n);
    entries.push_back(e);
  }
  if (complete_out) *complete_out = complete;
  return entries;
}

std::string EvaluationLog::open_file() const {
  if (std::filesystem::exists(path_)) {
    std::ifstream in(path_);
    if (!in) throw_system_error(path_, "cannot read the calibration log");
    std::stringstream buf;
    buf << in.rdbuf();
    in.close();
    std::string text = buf.str();
    std::size_t complete = 0;
    parse_evaluation_log(text, path_, fingerprint_, names_, &complete, inputs_);
    if (text.size() != complete) std::filesystem::resize_file(path_, complete);
    return text.substr(0, complete);
  }
  std::filesystem::create_directories(std::filesystem::path(path_).parent_path().empty()
                                          ? std::filesystem::path(".")
                                          : std::filesystem::path(path_).parent_path());
  const std::string text = header_text(fingerprint_, inputs_, names_);
  std::ofstream out(path_);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the calibration log", path_));
  return text;
}

EvaluationLog::EvaluationLog(std::string path, std::string fp, std::vector<std::string> names,
                             std::vector<LogInput> inputs, const Ranks& ranks)
    : ranks_(&ranks), path_(std::move(path)), fingerprint_(std::move(fp)), names_(std::move(names)),
      inputs_(std::move(inputs)) {
  const std::string text = ranks.from_root([&] { return open_file(); });
  entries_ = parse_evaluation_log(text, path_, fingerprint_, names_, nullptr, inputs_);
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    index_[{entries_[k].stage, entries_[k].params}] = k;
    ++counts_[entries_[k].stage];
  }
}

int EvaluationLog::count(const std::string& stage) const {
  const auto it = counts_.find(stage);
  return it == counts_.end() ? 0 : it->second;
}

bool EvaluationLog::contains(const std::string& stage, const std::vector<double>& params) const {
  return index_.count({stage, params}) > 0;
}

std::optional<Evaluation> EvaluationLog::find(const std::string& stage, const std::vector<double>& params) const {
  const auto it = index_.find({stage, params});
  if (it == index_.end()) return std::nullopt;
  ++replayed_;
  return entries_[it->second];
}

void EvaluationLog::append(const Evaluation& e) {
  // %.17g round-trips doubles exactly, so a replay finds exactly these parameters again.
  std::string line = fmt::format("{},{}", e.stage, e.index);
  for (double p : e.params) line += fmt::format(",{:.17g}", p);
  line += fmt::format(",{:.17g},{:.17g},{:.17g},{:.3f}\n", e.cost, e.cost_load, e.cost_unload, e.wall_seconds);
  ranks_->on_root([&] {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_APPEND);
    if (fd < 0) throw_system_error(path_, "cannot append to the calibration log");
    const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size()) && ::fsync(fd) == 0;
    const int err = errno;
    ::close(fd);
    errno = err ? err : EIO;
    // The evaluation is lost, the log as it was (a torn last line is dropped when it is read back).
    if (!ok) throw_system_error(path_, "writing the calibration log failed");
  });
  index_[{e.stage, e.params}] = entries_.size();
  ++counts_[e.stage];
  entries_.push_back(e);
}

}  // namespace aerobpm
