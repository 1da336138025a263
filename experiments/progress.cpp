#include "experiments/progress.hpp"

#include "kernel/ranks.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace aerobpm {

std::string format_duration(double s) {
  if (!(s >= 0.0) || s > 1e7) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

Progress::Progress(std::string label, std::size_t tasks, double log_every)
    : label_(std::move(label)), fraction_(std::max<std::size_t>(1, tasks), 0.0),
      status_(fraction_.size()), start_(std::chrono::steady_clock::now()), last_(start_), log_every_(log_every),
      tty_(isatty(fileno(stderr)) != 0), quiet_(!Ranks::world().root()) {}  // the root alone reports

Progress::Progress(Listener listener, std::size_t tasks) : Progress("", tasks) {
  listener_ = std::move(listener);
}

Progress::Progress() : Progress("", 1) { quiet_ = true; }

Progress::~Progress() { finish(); }

Progress& Progress::silent() {
  static thread_local Progress p;
  return p;
}

void Progress::update(std::size_t task, double fraction, const std::string& status) {
  if (quiet_) return;
  std::lock_guard lock(mutex_);
  if (listener_) return listener_(task, std::clamp(fraction, 0.0, 1.0), status);
  fraction_[task % fraction_.size()] = std::clamp(fraction, 0.0, 1.0);
  status_[task % status_.size()] = status;
  draw(false);
}

void Progress::draw(bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  // The first report is drawn at once: a run shows that it runs from its start, not after log_every_.
  if (!force && drawn_ && since_last < (tty_ ? 0.5 : log_every_)) return;
  drawn_ = true;
  last_ = now;
  double done = 0.0;
  for (double f : fraction_) done += f;
  done /= static_cast<double>(fraction_.size());
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = done > 1e-3 ? elapsed * (1.0 - done) / done : -1.0;
  std::string status;
  for (std::size_t k = 0; k < status_.size(); ++k)
    if (!status_[k].empty()) status += (status.empty() ? "" : " | ") + status_[k];
  if (tty_) {
    const int width = 24, filled = static_cast<int>(done * width + 0.5);
    std::fprintf(stderr, "\r%s [%s%s] %3.0f%% %s left %s\033[K", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), 100.0 * done, format_duration(left).c_str(),
                 status.c_str());
  } else {
    std::fprintf(stderr, "%s: %.0f%% done, %s elapsed, %s left. %s\n", label_.c_str(), 100.0 * done,
                 format_duration(elapsed).c_str(), format_duration(left).c_str(), status.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (quiet_ || finished_ || listener_) return;
  std::lock_guard lock(mutex_);
  finished_ = true;
  draw(true);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace aerobpm
