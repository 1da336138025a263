#include "io/hdf5_file.hpp"

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

namespace aerobpm::h5 {

struct File::Impl {
  std::string path;
  H5::H5File file;
  bool in_memory = false;  // created: written to path by close()
};

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what) {
  throw InputFileError(fmt::format("{}: {}: {}", file, object, what));
}
[[noreturn]] void fail_write(const std::string& file, const std::string& object, const std::string& what) {
  throw std::runtime_error(fmt::format("{}: {}: {}", file, object, what));
}

// HDF5 prints its error stack by default; we turn its exceptions into messages of our own instead.
void quiet() {
  static const bool done = [] {
    H5::Exception::dontPrint();
    return true;
  }();
  (void)done;
}

template <class T>
const H5::PredType& native_type() {
  if constexpr (std::is_same_v<T, double>) return H5::PredType::NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return H5::PredType::NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5::PredType::NATIVE_UINT8;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5::PredType::NATIVE_INT64;
  else return H5::PredType::NATIVE_UINT64;
}

template <class T>
H5T_class_t expected_class() {
  return std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
}

const char* kind_name(H5T_class_t c) {
  switch (c) {
    case H5T_FLOAT: return "floating-point numbers";
    case H5T_INTEGER: return "integers";
    case H5T_STRING: return "a string";
    default: return "another kind of data";
  }
}

H5::LinkCreatPropList with_parents() {
  H5::LinkCreatPropList l;
  l.setCreateIntermediateGroup(true);
  return l;
}

H5::StrType text_type() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

// HDF5 reads every element of a dataset or attribute into the buffer it is given: one value is read only from
// an object that holds one.
void require_one_value(const std::string& file, const std::string& what, const H5::AbstractDs& obj) {
  const hssize_t n = obj.getSpace().getSimpleExtentNpoints();
  if (n != 1) fail(file, what, fmt::format("holds {} values, expected one", n));
}

// The string of a dataset or an attribute. Variable-length strings go through the C API: one never written reads
// as a null pointer, which the C++ API's read into a std::string hands to strlen.
template <class Object>
std::string read_text(const std::string& file, const std::string& what, const Object& obj) {
  require_one_value(file, what, obj);
  const H5::StrType type = obj.getStrType();
  auto read = [&](void* buffer) {
    herr_t rc = 0;
    if constexpr (std::is_same_v<Object, H5::DataSet>)
      rc = H5Dread(obj.getId(), type.getId(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    else
      rc = H5Aread(obj.getId(), type.getId(), buffer);
    if (rc < 0) fail(file, what, "cannot read the string");
  };
  if (type.isVariableStr()) {
    char* text = nullptr;
    read(&text);
    const std::string out = text ? text : "";
    H5free_memory(text);
    return out;
  }
  std::string out(type.getSize(), '\0');
  read(out.data());
  return out.substr(0, out.find('\0'));  // as the C++ API reads it: up to the first null character
}

}  // namespace

File::File(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
File::File(File&&) noexcept = default;
File& File::operator=(File&&) noexcept = default;
File::~File() = default;

File File::create(const std::string& path) {
  quiet();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->in_memory = true;
  try {
    // The core driver without a backing store: the file lives in memory until close() writes its image.
    H5::FileAccPropList access;
    access.setCore(std::size_t(1) << 20, false);
    impl->file = H5::H5File(path, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  } catch (const H5::Exception& e) {
    fail_write(path, "/", "cannot create the HDF5 file (" + e.getDetailMsg() + ")");
  }
  return File(std::move(impl));
}

File File::open(const std::string& path) {
  quiet();
  if (!std::filesystem::exists(path)) fail(path, "/", "no such file");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  try {
    impl->file = H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    fail(path, "/", "not a readable HDF5 file (" + e.getDetailMsg() + ")");
  }
  return File(std::move(impl));
}

const std::string& File::path() const { return impl_->path; }

namespace {
// The image of a file built in memory, the file closed; throws naming the path.
std::vector<char> take_image(H5::H5File& file, const std::string& path) {
  std::vector<char> image;
  try {
    file.flush(H5F_SCOPE_GLOBAL);
    const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
    if (size < 0) throw H5::FileIException("H5Fget_file_image", "cannot take the file image");
    image.resize(std::size_t(size));
    if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size)
      throw H5::FileIException("H5Fget_file_image", "cannot take the file image");
    file.close();
  } catch (const H5::Exception& e) {
    fail_write(path, "/", "cannot finish the HDF5 file (" + e.getDetailMsg() + ")");
  }
  return image;
}
}  // namespace

void File::close() {
  if (!impl_->in_memory) {
    impl_->file.close();
    return;
  }
  const std::vector<char> image = take_image(impl_->file, impl_->path);
  impl_->in_memory = false;
  write_file_atomically(impl_->path, std::string_view(image.data(), image.size()));
}

void File::close(OutputSet& set) {
  if (!impl_->in_memory) throw std::logic_error(impl_->path + ": close(OutputSet&) of a file opened for reading");
  const std::vector<char> image = take_image(impl_->file, impl_->path);
  impl_->in_memory = false;
  set.write(impl_->path, std::string_view(image.data(), image.size()));
}

bool File::exists(const std::string& object) const {
  if (object == "/") return true;
  // H5Lexists needs every parent to exist, so walk down the path.
  std::size_t pos = 0;
  while ((pos = object.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(impl_->file.getId(), object.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(impl_->file.getId(), object.c_str(), H5P_DEFAULT) > 0;
}

namespace {
template <class T>
void write_array(H5::H5File& f, const std::string& path, const std::string& name, const T* data, std::size_t n,
                 std::size_t columns) {
  if (columns == 0 || n % columns != 0)
    fail_write(path, name, fmt::format("cannot write {} values as rows of {} columns", n, columns));
  try {
    const hsize_t dims[2] = {static_cast<hsize_t>(n / columns), static_cast<hsize_t>(columns)};
    const H5::DataSpace space(columns == 1 ? 1 : 2, dims);
    H5::DataSet ds = f.createDataSet(name, native_type<T>(), space, H5::DSetCreatPropList::DEFAULT,
                                     H5::DSetAccPropList::DEFAULT, with_parents());
    if (n > 0) ds.write(data, native_type<T>());
  } catch (const H5::Exception& e) {
    fail_write(path, name, "cannot write the dataset (" + e.getDetailMsg() + ")");
  }
}
}  // namespace

void File::write(const std::string& name, std::span<const double> d, std::size_t columns) {
  write_array(impl_->file, impl_->path, name, d.data(), d.size(), columns);
}
void File::write(const std::string& name, std::span<const std::uint32_t> d, std::size_t columns) {
  write_array(impl_->file, impl_->path, name, d.data(), d.size(), columns);
}
void File::write(const std::string& name, std::span<const std::uint8_t> d, std::size_t columns) {
  write_array(impl_->file, impl_->path, name, d.data(), d.size(), columns);
}
void File::write(const std::string& name, std::span<const Vec3> d) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  write_array(impl_->file, impl_->path, name, d.empty() ? nullptr : d[0].data(), 3 * d.size(), 3);
}

void File::write_string(const std::string& name, const std::string& text) {
  try {
    H5::DataSet ds = impl_->file.createDataSet(name, text_type(), H5::DataSpace(H5S_SCALAR),
                                               H5::DSetCreatPropList::DEFAULT, H5::DSetAccPropList::DEFAULT,
                                               with_parents());
    ds.write(text, text_type());
  } catch (const H5::Exception& e) {
    fail_write(impl_->path, name, "cannot write the string (" + e.getDetailMsg() + ")");
  }
}

namespace {
// Opens a dataset and checks its rank, columns, kind of number and rows; returns its number of rows.
H5::DataSet open_checked(const File& file, const H5::H5File& f, const std::string& name, H5T_class_t kind,
                         std::optional<std::size_t> rows, std::size_t columns, std::size_t& n_rows) {
  if (!file.exists(name)) fail(file.path(), name, "missing dataset");
  H5::DataSet ds;
  try {
    ds = f.openDataSet(name);
  } catch (const H5::Exception& e) {
    fail(file.path(), name, "not a dataset (" + e.getDetailMsg() + ")");
  }
  const H5T_class_t c = ds.getTypeClass();
  if (c != kind) fail(file.path(), name, fmt::format("holds {}, expected {}", kind_name(c), kind_name(kind)));
  const H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  const int want = columns == 1 ? 1 : 2;
  hsize_t dims[2] = {0, 0};
  if (rank == want) space.getSimpleExtentDims(dims);
  if (rank != want || (want == 2 && dims[1] != columns))
    fail(file.path(), name,
         columns == 1 ? fmt::format("has rank {}, expected a 1-D array", rank)
                      : fmt::format("has rank {} (columns {}), expected an N x {} array", rank,
                                    rank == 2 ? dims[1] : 0, columns));
  n_rows = static_cast<std::size_t>(dims[0]);
  if (rows && n_rows != *rows) fail(file.path(), name, fmt::format("has {} rows, expected {}", n_rows, *rows));
  // Values never written read as the fill value: without this, a few bytes of file could claim any number of
  // rows, and the reader would allocate the memory for them.
  H5D_space_status_t stored = H5D_SPACE_STATUS_ERROR;
  if (n_rows > 0 && (H5Dget_space_status(ds.getId(), &stored) < 0 || stored != H5D_SPACE_STATUS_ALLOCATED))
    fail(file.path(), name, fmt::format("has {} rows, but their values are not stored in the file", n_rows));
  return ds;
}
}  // namespace

template <class T>
std::vector<T> File::read(const std::string& name, std::optional<std::size_t> rows, std::size_t columns) const {
  std::size_t n = 0;
  const H5::DataSet ds = open_checked(*this, impl_->file, name, expected_class<T>(), rows, columns, n);
  std::vector<T> out(n * columns);
  try {
    if (!out.empty()) ds.read(out.data(), native_type<T>());
  } catch (const H5::Exception& e) {
    fail(impl_->path, name, "cannot read the dataset (" + e.getDetailMsg() + ")");
  }
  return out;
}

template std::vector<double> File::read<double>(const std::string&, std::optional<std::size_t>, std::size_t) const;
template std::vector<std::uint32_t> File::read<std::uint32_t>(const std::string&, std::optional<std::size_t>,
                                                              std::size_t) const;
template std::vector<std::uint8_t> File::read<std::uint8_t>(const std::string&, std::optional<std::size_t>,
                                                            std::size_t) const;

std::vector<Vec3> File::read_vec3(const std::string& name, std::optional<std::size_t> rows) const {
  const std::vector<double> flat = read<double>(name, rows, 3);
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

std::string File::read_string(const std::string& name) const {
  if (!exists(name)) fail(impl_->path, name, "missing dataset");
  try {
    const H5::DataSet ds = impl_->file.openDataSet(name);
    if (ds.getTypeClass() != H5T_STRING) fail(impl_->path, name, "expected a string dataset");
    return read_text(impl_->path, name, ds);
  } catch (const H5::Exception& e) {
    fail(impl_->path, name, "cannot read the string (" + e.getDetailMsg() + ")");
  }
}

std::size_t File::rows(const std::string& name) const {
  if (!exists(name)) fail(impl_->path, name, "missing dataset");
  try {
    const H5::DataSpace space = impl_->file.openDataSet(name).getSpace();
    hsize_t dims[2] = {0, 0};
    if (space.getSimpleExtentNdims() < 1 || space.getSimpleExtentNdims() > 2)
      fail(impl_->path, name, "expected a 1-D or 2-D array");
    space.getSimpleExtentDims(dims);
    return static_cast<std::size_t>(dims[0]);
  } catch (const H5::Exception& e) {
    fail(impl_->path, name, "cannot read the shape (" + e.getDetailMsg() + ")");
  }
}

namespace {
// Calls fn with the group or dataset an attribute belongs to; with create, missing groups are made first.
template <class Fn>
auto with_object(const File& file, H5::H5File& f, const std::string& object, bool create, Fn&& fn) {
  try {
    if (object != "/" && !file.exists(object)) {
      if (!create) fail(file.path(), object, "missing group or dataset");
      // Create the group and any missing parents, one level at a time.
      for (std::size_t pos = object.find('/', 1);; pos = object.find('/', pos + 1)) {
        const std::string part = object.substr(0, pos);
        if (!file.exists(part)) f.createGroup(part);
        if (pos == std::string::npos) break;
      }
    }
    if (object != "/" && f.childObjType(object) == H5O_TYPE_DATASET) {
      H5::DataSet d = f.openDataSet(object);
      return fn(static_cast<H5::H5Object&>(d));
    }
    H5::Group g = f.openGroup(object);
    return fn(static_cast<H5::H5Object&>(g));
  } catch (const H5::Exception& e) {
    if (create) fail_write(file.path(), object, "cannot open (" + e.getDetailMsg() + ")");
    fail(file.path(), object, "cannot open (" + e.getDetailMsg() + ")");
  }
}

template <class T>
void put_attribute(const File& file, H5::H5File& f, const std::string& object, const std::string& name,
                   const T& value) {
  with_object(file, f, object, true, [&](H5::H5Object& obj) {
    try {
      if (obj.attrExists(name)) obj.removeAttr(name);
      if constexpr (std::is_same_v<T, std::string>) {
        obj.createAttribute(name, text_type(), H5::DataSpace(H5S_SCALAR)).write(text_type(), value);
      } else {
        obj.createAttribute(name, native_type<T>(), H5::DataSpace(H5S_SCALAR)).write(native_type<T>(), &value);
      }
    } catch (const H5::Exception& e) {
      fail_write(file.path(), object, fmt::format("cannot write attribute {} ({})", name, e.getDetailMsg()));
    }
  });
}

template <class T>
T get_attribute(const File& file, H5::H5File& f, const std::string& object, const std::string& name) {
  return with_object(file, f, object, false, [&](H5::H5Object& obj) -> T {
    if (!obj.attrExists(name)) fail(file.path(), object, fmt::format("missing attribute {}", name));
    const H5::Attribute a = obj.openAttribute(name);
    const H5T_class_t want = std::is_same_v<T, std::string> ? H5T_STRING : expected_class<T>();
    if (a.getTypeClass() != want)
      fail(file.path(), object,
           fmt::format("attribute {} holds {}, expected {}", name, kind_name(a.getTypeClass()), kind_name(want)));
    const std::string what = fmt::format("{} attribute {}", object, name);
    if constexpr (std::is_same_v<T, std::string>) {
      return read_text(file.path(), what, a);
    } else {
      require_one_value(file.path(), what, a);
      T value{};
      a.read(native_type<T>(), &value);
      return value;
    }
  });
}
}  // namespace

void File::set_attribute(const std::string& o, const std::string& n, double v) {
  put_attribute(*this, impl_->file, o, n, v);
}
void File::set_attribute(const std::string& o, const std::string& n, std::int64_t v) {
  put_attribute(*this, impl_->file, o, n, v);
}
void File::set_attribute(const std::string& o, const std::string& n, std::uint64_t v) {
  put_attribute(*this, impl_->file, o, n, v);
}
void File::set_attribute(const std::string& o, const std::string& n, const std::string& v) {
  put_attribute(*this, impl_->file, o, n, v);
}
bool File::has_attribute(const std::string& o, const std::string& n) const {
  if (!exists(o)) return false;
  return with_object(*this, impl_->file, o, false, [&](H5::H5Object& obj) { return obj.attrExists(n); });
}
double File::double_attribute(const std::string& o, const std::string& n) const {
  return get_attribute<double>(*this, impl_->file, o, n);
}
std::int64_t File::int_attribute(const std::string& o, const std::string& n) const {
  return get_attribute<std::int64_t>(*this, impl_->file, o, n);
}
std::uint64_t File::uint_attribute(const std::string& o, const std::string& n) const {
  return get_attribute<std::uint64_t>(*this, impl_->file, o, n);
}
std::string File::string_attribute(const std::string& o, const std::string& n) const {
  return get_attribute<std::string>(*this, impl_->file, o, n);
}

}  // namespace aerobpm::h5
