#include "experiments/warnings.hpp"

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <mutex>

namespace aerobpm {

class WarningRecorder::Sink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<std::string> messages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn) messages_.emplace_back(msg.payload.data(), msg.payload.size());
  }
  void flush_() override {}

 private:
  std::vector<std::string> messages_;
};

WarningRecorder::WarningRecorder() : sink_(std::make_shared<Sink>()) {
  spdlog::default_logger()->sinks().push_back(sink_);
}

WarningRecorder::~WarningRecorder() {
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
}

std::vector<std::string> WarningRecorder::messages() const { return sink_->messages(); }

std::string warnings_markdown(const std::vector<std::string>& messages) {
  if (messages.empty()) return {};
  std::string md = "## Warnings\n\n";
  for (const std::string& m : messages) md += "- " + m + "\n";
  return md + "\n";
}

}  // namespace aerobpm
