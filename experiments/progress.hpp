#pragma once
// Progress of long runs on stderr: a bar with the expected time left on a terminal, plain periodic log lines
// otherwise (CI logs, pipes). Several tasks running at once (specimens in parallel) report into one bar.
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace aerobpm {

class Progress {
 public:
  // tasks: how many parallel tasks share the bar; log_every: seconds between log lines off a terminal.
  Progress(std::string label, std::size_t tasks = 1, double log_every = 30.0);
  // Hands every update to `listener` instead of drawing (the Python module's progress callbacks): one call at a
  // time, from the thread that runs the task.
  using Listener = std::function<void(std::size_t task, double fraction, const std::string& status)>;
  Progress(Listener listener, std::size_t tasks);
  ~Progress();
  // Task `task` is `fraction` (0..1) done; `status` is a short free text (strain, energy ratio...).
  void update(std::size_t task, double fraction, const std::string& status);
  void finish();
  // A silent instance for tests and library callers that want no output.
  static Progress& silent();

 private:
  Progress();
  void draw(bool force);
  std::string label_;
  Listener listener_;
  std::vector<double> fraction_;
  std::vector<std::string> status_;
  std::chrono::steady_clock::time_point start_, last_;
  double log_every_;
  bool tty_ = false, quiet_ = false, finished_ = false, drawn_ = false;
  std::mutex mutex_;
};

std::string format_duration(double seconds);

// Steps between an experiment's progress reports besides those at its energy samples, which a slow punch takes
// long to reach (Progress throttles the drawing).
inline constexpr int kStepsPerProgressReport = 256;

}  // namespace aerobpm
