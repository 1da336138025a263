#pragma once
// Outputs replace their previous version only when they are complete. A file is written to a temporary file in
// its own folder (so that the rename cannot cross file systems), every write and the close are checked, the data
// is flushed to the disk (fsync), and only then is it renamed over the old file; the folder is synced too, so the
// rename itself survives a crash. On any error the old file stays as it was, the temporary is removed, and the
// message names the path and the system's reason (e.g. "No space left on device").
#include <string>
#include <string_view>

namespace aerobpm {

class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary unless committed
  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // fsync of the temporary, rename over the final path, fsync of the folder. Throws std::runtime_error.
  void commit();

 private:
  std::string final_, temp_;
  bool committed_ = false;
};

// Writes text to path through an AtomicFile.
void write_file_atomically(const std::string& path, std::string_view data);

// "<path>: <what>: <strerror(errno)>", for errors of system calls.
[[noreturn]] void throw_system_error(const std::string& path, const std::string& what);

}  // namespace aerobpm
