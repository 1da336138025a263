#pragma once
// Outputs replace their previous version only when they are complete. A file is written to a temporary file in
// its own folder (so that the rename cannot cross file systems), every write and the close are checked, the data
// is flushed to the disk (fsync), and only then is it renamed over the old file; the folder is synced too, so the
// rename itself survives a crash. On any error the old file stays as it was, the temporary is removed, and the
// message names the path and the system's reason (e.g. "No space left on device"). A final path that is a
// symbolic link is written through to its target (the link stays a link). An interrupted run (SIGINT, SIGTERM)
// removes its temporaries (interrupt.hpp).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/interrupt.hpp"

namespace aerobpm {

class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary unless committed
  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // fsync of the temporary (throws std::runtime_error naming the final path and the system's reason).
  void sync() const;
  // sync(), rename over the final path, fsync of the folder. Throws std::runtime_error.
  void commit();

 private:
  std::string final_, temp_;
  InterruptCleanup cleanup_;  // the temporary is removed on SIGINT / SIGTERM too
  bool committed_ = false;
};

// Writes text to path through an AtomicFile.
void write_file_atomically(const std::string& path, std::string_view data);

// The files of one run as one set: each is written to its temporary (checked, as AtomicFile), and only when every
// one is complete and on the disk are they renamed into place, one after the other. A run that fails while
// writing (a full disk, a size limit, an error in between) thus replaces none of the previous run's files: the
// folder holds the old set or the new one, not a mixture (a CSV pair of two exports, a curve beside another run's
// final states). Renaming at the end rather than a manifest checked on read: every reader (ParaView, another
// tool reading the CSV pair, a script) then sees a consistent set without knowing of any manifest; the only window
// for a mixture is the renames themselves, a few system calls after all the data is on the disk.
class OutputSet {
 public:
  // Writes data to path's temporary; throws naming the path and the system's reason. A path given twice is an
  // error (two outputs of one run would overwrite each other).
  void write(const std::string& path, std::string_view data);
  // Where path's new content is now: its temporary if it is in the set, else path itself (a file of no set).
  std::string staged(const std::string& path) const;
  // The temporary for a file another program writes (a figure): committed if that program made it; if not, the
  // previous file at path is removed at commit, so that no figure of another run is left beside this run's data.
  std::string external(const std::string& path);
  // Renames every temporary into place. Without commit() (an exception) the temporaries are removed.
  void commit();

 private:
  AtomicFile& add(const std::string& path);
  std::vector<std::unique_ptr<AtomicFile>> files_;
};

// "<path>: <what>: <strerror(errno)>", for errors of system calls.
[[noreturn]] void throw_system_error(const std::string& path, const std::string& what);

}  // namespace aerobpm
