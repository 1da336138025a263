#pragma once
// A fuzz input as a file, for readers that take a path: one file per process and name in /dev/shm (memory; several
// fuzzers may run at once), removed at exit.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_check.hpp"

namespace aerobpm::fuzz {

class InputFile {
 public:
  explicit InputFile(const std::string& name)
      : path_("/dev/shm/aerobpm_fuzz_" + std::to_string(::getpid()) + "_" + name) {}
  ~InputFile() { ::unlink(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  void write(const std::uint8_t* data, std::size_t size) const {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    check(fd >= 0, "cannot create an input file in /dev/shm");
    check(::write(fd, data, size) == static_cast<ssize_t>(size), "cannot write an input file");
    ::close(fd);
  }

 private:
  std::string path_;
};

}  // namespace aerobpm::fuzz
