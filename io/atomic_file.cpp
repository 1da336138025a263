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

// An output that is a symbolic link is written through to its target: renaming over the link itself would
// replace the link by a plain file, and whatever the link stands for (a shared results folder) would keep the
// old file. The temporary goes beside the target, so the rename stays within its file system.
std::string through_links(std::string path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : target.string();
}

// Whether an output path (a link followed) is the file an AtomicFile writes.
bool writes(const AtomicFile& f, const std::string& path) {
  return std::filesystem::path(f.final_path()).lexically_normal() ==
         std::filesystem::path(through_links(path)).lexically_normal();
}
}  // namespace

AtomicFile::AtomicFile(std::string final_path)
    : final_(through_links(std::move(final_path))),
      temp_(fmt::format("{}.tmp{}", final_, static_cast<long>(::getpid()))),
      cleanup_(temp_) {}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::sync() const { sync_path(temp_, O_RDONLY, final_); }

void AtomicFile::commit() {
  sync();
  if (std::rename(temp_.c_str(), final_.c_str()) != 0) throw_system_error(final_, "cannot move the finished file into place");
  committed_ = true;
  const std::string folder = std::filesystem::path(final_).parent_path().string();
  sync_path(folder.empty() ? "." : folder, O_RDONLY | O_DIRECTORY, final_);
}

namespace {
// Writes text to the temporary of out, every write and the close checked.
void write_temporary(const AtomicFile& out, std::string_view text) {
  const std::string& path = out.final_path();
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
}
}  // namespace

void write_file_atomically(const std::string& path, std::string_view text) {
  AtomicFile out(path);
  write_temporary(out, text);
  out.commit();
}

std::string OutputSet::staged(const std::string& path) const {
  for (const auto& f : files_)
    if (writes(*f, path)) return f->temp_path();
  return path;
}

AtomicFile& OutputSet::add(const std::string& path) {
  for (const auto& f : files_)
    if (writes(*f, path))
      throw std::invalid_argument(fmt::format("{}: named twice as an output of this run", path));
  files_.push_back(std::make_unique<AtomicFile>(path));
  return *files_.back();
}

void OutputSet::write(const std::string& path, std::string_view data) { write_temporary(add(path), data); }

std::string OutputSet::external(const std::string& path) { return add(path).temp_path(); }

void OutputSet::commit() {
  std::vector<AtomicFile*> made, missing;  // missing: an external file its program did not make
  for (const auto& f : files_) (std::filesystem::exists(f->temp_path()) ? made : missing).push_back(f.get());
  for (AtomicFile* f : made) f->sync();
  for (AtomicFile* f : missing) std::remove(f->final_path().c_str());
  for (AtomicFile* f : made) f->commit();
  files_.clear();
}

}  // namespace aerobpm
