#include "experiments/subprocess.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "io/interrupt.hpp"

extern char** environ;

namespace aerobpm {

namespace {
// Our environment without what an MPI launcher put there: a child started by a rank (a study's `aerobpm
// compress`) is a process of its own, and with these variables it would take itself for a rank of our job.
std::vector<char*> child_environment() {
  std::vector<char*> env;
  for (char** e = environ; *e; ++e) {
    const std::string_view v(*e);
    if (v.starts_with("OMPI_") || v.starts_with("PMIX_") || v.starts_with("PMI_")) continue;
    env.push_back(*e);
  }
  env.push_back(nullptr);
  return env;
}
}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) throw std::invalid_argument("run_process: no program given");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  std::vector<char*> env = child_environment();
  const int err = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  ProcessResult r;
  if (err != 0) {
    spdlog::warn("cannot start {}: {}", argv[0], std::strerror(err));
    return r;
  }
  int status = 0;
  rusage usage{};
  {
    const InterruptForward forward(pid);  // an interrupted parent ends its child too (io/interrupt.hpp)
    while (wait4(pid, &status, 0, &usage) < 0)
      if (errno != EINTR) return r;
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_memory_mb = double(usage.ru_maxrss) / 1024.0;  // Linux reports kilobytes
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

std::string scripts_dir() {
  // The shared object that holds this function (the Python module, loaded by its full path), else the executable.
  Dl_info info{};
  std::filesystem::path binary = "/proc/self/exe";
  if (dladdr(reinterpret_cast<void*>(&scripts_dir), &info) && info.dli_fname &&
      std::string_view(info.dli_fname).find(".so") != std::string_view::npos)
    binary = info.dli_fname;
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::canonical(binary, ec);
  return ((ec ? binary : resolved).parent_path().parent_path() / "share" / "aerobpm" / "scripts").string();
}

bool run_python_script(const std::string& script, const std::vector<std::string>& args) {
  const std::string path = scripts_dir() + "/" + script;
  if (!std::filesystem::exists(path)) {
    spdlog::warn("no plot: {} does not exist (the scripts are installed with the executable: cmake --install)", path);
    return false;
  }
  std::vector<std::string> argv = {"/usr/bin/python3", path};
  argv.insert(argv.end(), args.begin(), args.end());
  if (run_process(argv).ok()) return true;
  spdlog::warn("{} failed: is /usr/bin/python3 with matplotlib installed (scripts/setup.sh)?", path);
  return false;
}

}  // namespace aerobpm
