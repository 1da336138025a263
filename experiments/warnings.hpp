#pragma once
// The warnings a job logs, kept for its report: a warning on stderr scrolls away, the report stays with the
// results (a fast punch, an extrapolated density, a modulus step that did not converge).
#include <memory>
#include <string>
#include <vector>

namespace aerobpm {

class WarningRecorder {
 public:
  WarningRecorder();   // from now on, every warning of the default logger is also kept here
  ~WarningRecorder();  // ... until this one goes
  WarningRecorder(const WarningRecorder&) = delete;
  WarningRecorder& operator=(const WarningRecorder&) = delete;

  std::vector<std::string> messages() const;

 private:
  class Sink;
  std::shared_ptr<Sink> sink_;
};

// A "## Warnings" section listing them, or nothing when there are none.
std::string warnings_markdown(const std::vector<std::string>& messages);

}  // namespace aerobpm
