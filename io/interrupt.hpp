#pragma once
// SIGINT and SIGTERM end a run cleanly: the handler removes the temporaries of the outputs being written
// (atomic_file.hpp registers each one while it exists), sends the same signal to the child processes running
// (a study's `aerobpm compress`, registered by run_process), and exits with 128 + the signal number, as a shell
// reports a command ended by that signal. Everything the handler does is async-signal-safe: it reads fixed slots
// filled before the signal (unlink, kill, _exit; no allocation, no locks).
#include <string>
#include <sys/types.h>

namespace aerobpm {

// Installs the handlers for SIGINT and SIGTERM (once, in main).
void install_interrupt_handlers();

// A temporary file removed if the process is interrupted while it exists: registered for the object's lifetime.
// Paths beyond the slots (more temporaries at once than any run writes) or too long for one are not registered.
class InterruptCleanup {
 public:
  explicit InterruptCleanup(const std::string& path);
  InterruptCleanup(const InterruptCleanup&) = delete;
  InterruptCleanup& operator=(const InterruptCleanup&) = delete;
  ~InterruptCleanup();

 private:
  int slot_ = -1;
};

// A child process that receives the signal the parent is interrupted with, for the object's lifetime.
class InterruptForward {
 public:
  explicit InterruptForward(pid_t child);
  InterruptForward(const InterruptForward&) = delete;
  InterruptForward& operator=(const InterruptForward&) = delete;
  ~InterruptForward();

 private:
  int slot_ = -1;
};

}  // namespace aerobpm
