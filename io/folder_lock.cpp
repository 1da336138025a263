#include "io/folder_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace aerobpm {

namespace {
// Temporaries of outputs (atomic_file.hpp) that a killed run left: "<name>.tmp<pid>". Only the holder of the lock
// writes into the folder, so once it is ours every such file is stale.
void remove_stale_temporaries(const std::string& folder) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const auto at = name.rfind(".tmp");
    if (at == std::string::npos || at + 4 == name.size()) continue;
    if (name.find_first_not_of("0123456789", at + 4) != std::string::npos) continue;
    std::filesystem::remove(entry.path(), ec);
  }
}

std::string read_holder(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, std::size_t(n)) : std::string("another run");
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}
}  // namespace

namespace {
// Takes the exclusive lock of lock_path for a run described by `what`; a lock held by another process is an
// error naming `shown` (the output) and the holder. Returns the descriptor that holds the lock.
int take_lock(const std::string& lock_path, const std::string& shown, const std::string& what, const char* kind,
              const char* other) {
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw_system_error(shown, fmt::format("cannot write into the {}'s folder", kind));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = read_holder(fd);
    ::close(fd);
    throw std::runtime_error(
        fmt::format("{}: the output {} is in use by {}; wait for it to finish or give {}", shown, kind, holder, other));
  }
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  const std::string me = fmt::format("{} (pid {}, since {})\n", what, static_cast<long>(::getpid()), when);
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    ::close(fd);
    throw_system_error(shown, fmt::format("cannot write into the {}'s folder", kind));
  }
  return fd;
}
}  // namespace

FolderLock::FolderLock(const std::string& folder, const std::string& what) : folder_(folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec))
    throw std::runtime_error(fmt::format("{}: the output folder is a file, not a folder", folder));
  fs::create_directories(folder, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output folder: {}", folder, ec.message()));
  fd_ = take_lock((fs::path(folder) / ".aerobpm.lock").string(), folder, what, "folder",
                  "another output folder (-o)");
  remove_stale_temporaries(folder);
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays for the next run
}

FileLock::FileLock(const std::string& path, const std::string& what) {
  const std::filesystem::path p(path);
  const std::string lock = (p.parent_path() / ("." + p.filename().string() + ".lock")).string();
  fd_ = take_lock(lock, path, what, "file", "another output file (-o)");
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace aerobpm
