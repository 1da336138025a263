#pragma once
// Small reusable HDF5 helpers: 1-D and N x k datasets of double / uint32 / uint8, N x 3 datasets from Vec3
// arrays, string datasets, and double / integer / string attributes on groups and datasets. Parent groups are
// created on demand. Every error names the file and the object. The HDF5 headers stay inside hdf5_file.cpp.
//
// Typical use (the specimen, later the final state of an experiment):
//   h5::File f = h5::File::create(tmp);                 f.write("/particles/position", positions);
//   f.set_attribute("/", "aerobpm_version", std::string(AEROBPM_VERSION));
//   h5::File g = h5::File::open(path);                  auto r = g.read<double>("/particles/radius", n);
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kernel/vec3.hpp"

namespace aerobpm {
class OutputSet;
}

namespace aerobpm::h5 {

class File {
 public:
  // A new file, built in memory: close() writes it to path atomically (atomic_file.hpp), replacing a previous
  // file only when the whole image is on the disk. Without close() nothing is written.
  static File create(const std::string& path);
  static File open(const std::string& path);    // existing file, read-only
  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  ~File();

  const std::string& path() const;
  // A created file: writes it to its path (throws, naming the path and the system's reason, when that fails;
  // the previous file at the path is then untouched). An opened file: closes it.
  void close();
  // A created file: adds its image to a set of outputs, written with the others (atomic_file.hpp).
  void close(OutputSet& set);
  bool exists(const std::string& object) const;  // a group or dataset at this absolute path

  // Row-major data; columns == 1 writes a 1-D dataset, otherwise (size / columns) x columns.
  void write(const std::string& name, std::span<const double> data, std::size_t columns = 1);
  void write(const std::string& name, std::span<const std::uint32_t> data, std::size_t columns = 1);
  void write(const std::string& name, std::span<const std::uint8_t> data, std::size_t columns = 1);
  void write(const std::string& name, std::span<const Vec3> data);  // N x 3 doubles
  void write_string(const std::string& name, const std::string& text);

  // Reads a dataset written as above. Throws (naming file and dataset) if it is missing, has the wrong rank,
  // number of columns or kind of number, or (when rows is given) a different number of rows.
  template <class T>
  std::vector<T> read(const std::string& name, std::optional<std::size_t> rows = {}, std::size_t columns = 1) const;
  std::vector<Vec3> read_vec3(const std::string& name, std::optional<std::size_t> rows = {}) const;
  std::string read_string(const std::string& name) const;
  // Number of rows (first dimension) of a dataset.
  std::size_t rows(const std::string& name) const;

  // Attributes on an existing group or dataset ("/" is the root group); set_attribute creates missing groups.
  void set_attribute(const std::string& object, const std::string& name, double value);
  void set_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& name, std::uint64_t value);
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  bool has_attribute(const std::string& object, const std::string& name) const;
  double double_attribute(const std::string& object, const std::string& name) const;
  std::int64_t int_attribute(const std::string& object, const std::string& name) const;
  std::uint64_t uint_attribute(const std::string& object, const std::string& name) const;
  std::string string_attribute(const std::string& object, const std::string& name) const;

 private:
  struct Impl;
  explicit File(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

extern template std::vector<double> File::read<double>(const std::string&, std::optional<std::size_t>,
                                                       std::size_t) const;
extern template std::vector<std::uint32_t> File::read<std::uint32_t>(const std::string&,
                                                                     std::optional<std::size_t>, std::size_t) const;
extern template std::vector<std::uint8_t> File::read<std::uint8_t>(const std::string&, std::optional<std::size_t>,
                                                                   std::size_t) const;


}  // namespace aerobpm::h5
