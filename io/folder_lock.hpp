#pragma once
// One run per output folder. A run takes an exclusive lock on <folder>/.aerobpm.lock for its whole duration
// (flock: the kernel drops it when the process ends, however it ends, so the lock of a dead process is taken
// over without any clean-up); a second run into the same folder refuses at once and names the holder. Taking
// the lock also checks the folder before any simulation starts: it is created if missing, and a path that is a
// file or a folder that cannot be written is an error naming the path and the system's reason.
#include <string>

namespace aerobpm {

class FolderLock {
 public:
  // `what` describes the run for a second one that finds the folder taken (e.g. "aerobpm calibrate x.toml").
  FolderLock(const std::string& folder, const std::string& what);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  int fd_ = -1;
};

// One run per output file, for the commands that write a file and not a folder (generate, import): the lock is
// .<name>.lock beside the file, taken and reported as FolderLock's.
class FileLock {
 public:
  FileLock(const std::string& path, const std::string& what);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

 private:
  int fd_ = -1;
};

}  // namespace aerobpm
