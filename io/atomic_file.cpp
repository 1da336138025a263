#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace aerobpm {

void throw_system_error(const std::string& path, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}: {}", path, what, std::strerror(errno)));
}

namespace {
void sync_path(const std::string& path, int flags, const std::string& shown) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) throw_system_error(shown, "cannot open to flush it to the disk");
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    throw_system_error(shown, "cannot flush to the disk");
  }
  ::close(fd);
}
}  // namespace

AtomicFile::AtomicFile(std::string final_path)
    : final_(std::move(final_path)), temp_(fmt::format("{}.tmp{}", final_, static_cast<long>(::getpid()))) {}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  sync_path(temp_, O_RDONLY, final_);
  if (std::rename(temp_.c_str(), final_.c_str()) != 0) throw_system_error(final_, "cannot move the finished file into place");
  committed_ = true;
  const std::string folder = std::filesystem::path(final_).parent_path().string();
  sync_path(folder.empty() ? "." : folder, O_RDONLY | O_DIRECTORY, final_);
}

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile out(path);
  const int fd = ::open(out.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_system_error(path, "cannot create the file");
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      errno = n == 0 ? EIO : err;
      throw_system_error(path, "cannot write");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw_system_error(path, "cannot write");
  out.commit();
}

}  // namespace aerobpm
