#pragma once
// Child processes without a shell: arguments are passed as they are (no quoting, no word splitting), so labels
// and paths with spaces, quotes or `$` reach the child unchanged.
#include <string>
#include <vector>

namespace aerobpm {

struct ProcessResult {
  int exit_code = -1;          // the child's exit status; -1 when it was killed by a signal or could not start
  int signal = 0;              // the signal that ended it, if any
  double wall_seconds = 0.0;
  double peak_memory_mb = 0.0; // the child's peak resident set size
  bool ok() const { return exit_code == 0; }
};

// Runs argv[0] (a path, not looked up in PATH) with argv[1..] and waits for it. With a log path, the child's
// stdout and stderr go to that file (truncated); otherwise it shares ours.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path = "");

// The plotting scripts' folder: share/aerobpm/scripts beside the binary that holds this code (bin/aerobpm or the
// Python module), as `cmake --install` lays it out and the build tree mirrors it, so a moved or installed tree
// finds its own scripts.
std::string scripts_dir();

// Runs <scripts_dir>/<script> with /usr/bin/python3 (the Debian interpreter that has matplotlib). Returns false,
// with a warning naming the script and the likely cause, when it fails: a missing plot never fails a run.
bool run_python_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace aerobpm
