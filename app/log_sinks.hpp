#pragma once
// Where the executable's log lines go: progress and results (info) to stdout as before, warnings and errors to
// stderr, so that a pipeline that keeps stdout still sees what went wrong.
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <memory>
#include <mutex>

namespace aerobpm::cli {

// Colours only on a colour terminal (spdlog's automatic mode: never in a pipe or a file), and never with NO_COLOR
// set (no-color.org).
class SplitSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  SplitSink() {
    const auto mode = std::getenv("NO_COLOR") ? spdlog::color_mode::never : spdlog::color_mode::automatic;
    out_.set_color_mode(mode);
    err_.set_color_mode(mode);
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn)
      err_.log(msg);
    else
      out_.log(msg);
  }
  void flush_() override {
    out_.flush();
    err_.flush();
  }
  void set_pattern_(const std::string& pattern) override {
    out_.set_pattern(pattern);
    err_.set_pattern(pattern);
  }
  void set_formatter_(std::unique_ptr<spdlog::formatter> f) override {
    err_.set_formatter(f->clone());
    out_.set_formatter(std::move(f));
  }

 private:
  spdlog::sinks::stdout_color_sink_st out_;
  spdlog::sinks::stderr_color_sink_st err_;
};

inline void log_to_stdout_and_stderr() {
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("", std::make_shared<SplitSink>()));
}

}  // namespace aerobpm::cli
