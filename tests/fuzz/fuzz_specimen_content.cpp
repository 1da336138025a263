// Fuzzes the specimen loader (load_specimen) on well-formed HDF5 files with fuzzed content. fuzz_specimen feeds it
// raw bytes, which mostly exercise libhdf5's decoder of the file format and stop at its own bugs; here HDF5 writes
// every file, so each input reaches the loader's own checks. A file is the template (the build's corpus/specimen/
// three_particles.h5, written by save_specimen) rebuilt object by object, and for each group, attribute and
// dataset the input chooses: as in the template, missing, other values, another type, another shape, a huge
// shape with no data stored, or a string never written. An empty input gives the template itself.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "specimen/specimen_io.hpp"
#include "tests/fuzz/specimen_check.hpp"

using namespace aerobpm;
using aerobpm::fuzz::check;
using aerobpm::fuzz::check_specimen;
using aerobpm::fuzz::refused_or_ok;

namespace {

// A dataset, or an attribute of the object at `path`, as the template holds it.
struct Object {
  std::string path, attribute;  // attribute empty for a dataset
  hid_t type = -1;              // its type in the file
  std::vector<hsize_t> dims;    // empty: a scalar
  std::vector<unsigned char> values;
  std::vector<std::string> texts;  // instead of values, for a variable-length string
};

struct Template {
  std::vector<std::string> groups;  // parents before children
  std::vector<Object> objects;
};

std::size_t points(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

hid_t string_type(std::size_t size) {  // H5T_VARIABLE for a variable-length one
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, size);
  return t;
}

// Writes (or, write false, reads) all values of a dataset or an attribute, in the type `type`.
herr_t transfer(hid_t id, bool dataset, hid_t type, void* buffer, bool write) {
  if (dataset)
    return write ? H5Dwrite(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer)
                 : H5Dread(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
  return write ? H5Awrite(id, type, buffer) : H5Aread(id, type, buffer);
}

void read_values(hid_t id, bool dataset, Object& o) {
  const hid_t space = dataset ? H5Dget_space(id) : H5Aget_space(id);
  o.dims.resize(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, o.dims.data(), nullptr);
  H5Sclose(space);
  const std::size_t n = points(o.dims);
  if (H5Tis_variable_str(o.type) > 0) {
    std::vector<char*> texts(n);
    check(transfer(id, dataset, o.type, texts.data(), false) >= 0, "cannot read the template");
    for (char* t : texts) o.texts.emplace_back(t ? t : ""), H5free_memory(t);
  } else {
    o.values.resize(n * H5Tget_size(o.type));
    check(transfer(id, dataset, o.type, o.values.data(), false) >= 0, "cannot read the template");
  }
}

Template read_template(const std::string& path) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  check(f >= 0, "cannot open the template");
  std::vector<std::pair<std::string, H5O_type_t>> found;
  auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    const std::string path = std::string(name) == "." ? "/" : "/" + std::string(name);
    static_cast<decltype(found)*>(data)->emplace_back(path, info->type);
    return 0;
  };
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, visit, &found, H5O_INFO_BASIC);
  Template t;
  for (const auto& [path, kind] : found) {
    if (kind == H5O_TYPE_GROUP) t.groups.push_back(path);
    if (kind == H5O_TYPE_DATASET) {
      Object o{path, "", -1, {}, {}, {}};
      const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
      o.type = H5Dget_type(d);
      read_values(d, true, o);
      H5Dclose(d);
      t.objects.push_back(std::move(o));
    }
    H5O_info_t info;
    H5Oget_info_by_name2(f, path.c_str(), &info, H5O_INFO_NUM_ATTRS, H5P_DEFAULT);
    for (hsize_t k = 0; k < info.num_attrs; ++k) {
      const hid_t a = H5Aopen_by_idx(f, path.c_str(), H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT);
      char name[256] = {};
      H5Aget_name(a, sizeof name - 1, name);
      Object o{path, name, H5Aget_type(a), {}, {}, {}};
      read_values(a, false, o);
      H5Aclose(a);
      t.objects.push_back(std::move(o));
    }
  }
  H5Fclose(f);
  check(!t.objects.empty(), "the template is empty");
  return t;
}

// The types an object may take instead of its own.
hid_t other_type(FuzzedDataProvider& in) {
  static const std::vector<hid_t> types = {H5T_NATIVE_DOUBLE, H5T_NATIVE_FLOAT,  H5T_NATIVE_INT64,
                                           H5T_NATIVE_UINT64, H5T_NATIVE_UINT32, H5T_NATIVE_UINT8,
                                           H5T_NATIVE_INT8,   string_type(H5T_VARIABLE), string_type(8)};
  return types[in.ConsumeIntegralInRange<std::size_t>(0, types.size() - 1)];
}

void write_object(hid_t file, hid_t lcpl, const Object& o, FuzzedDataProvider& in) {
  enum { as_template, missing, other_values, another_type, another_shape, huge_unstored, unwritten_string, count };
  const int choice = in.ConsumeIntegralInRange<int>(0, count - 1);
  if (choice == missing) return;
  hid_t type = o.type;
  std::vector<hsize_t> dims = o.dims;
  if (choice == another_type) type = other_type(in);
  if (choice == another_shape) {
    dims.resize(in.ConsumeIntegralInRange<std::size_t>(0, 2));
    for (hsize_t& d : dims) d = in.ConsumeIntegralInRange<hsize_t>(0, 5);
  }
  if (choice == huge_unstored) {
    if (dims.empty()) dims = {1};
    dims[0] = hsize_t(1) << in.ConsumeIntegralInRange<int>(20, 40);
  }
  static const hid_t variable_string = string_type(H5T_VARIABLE);
  if (choice == unwritten_string) type = variable_string;
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const bool dataset = o.attribute.empty();
  const hid_t id = dataset ? H5Dcreate2(file, o.path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT)
                           : H5Acreate_by_name(file, o.path.c_str(), o.attribute.c_str(), type, space, H5P_DEFAULT,
                                               H5P_DEFAULT, H5P_DEFAULT);
  H5Sclose(space);
  if (id < 0) return;  // e.g. an attribute too large for its object header: as if missing
  if (choice != huge_unstored && choice != unwritten_string) {
    const bool own = choice == as_template || (choice == another_shape && dims == o.dims);
    const std::size_t n = points(dims);
    if (H5Tis_variable_str(type) > 0) {
      std::vector<std::string> texts = o.texts;
      if (!own || texts.size() != n) {
        texts.clear();
        for (std::size_t k = 0; k < n; ++k) texts.push_back(in.ConsumeRandomLengthString(64));
      }
      std::vector<const char*> pointers;
      for (const std::string& s : texts) pointers.push_back(s.c_str());
      transfer(id, dataset, type, pointers.data(), true);
    } else {
      std::vector<unsigned char> bytes = o.values;
      if (choice == other_values || !own || H5Tequal(type, o.type) <= 0) {
        bytes = in.ConsumeBytes<unsigned char>(n * H5Tget_size(type));
        bytes.resize(n * H5Tget_size(type));
      }
      transfer(id, dataset, type, bytes.data(), true);
    }
  }
  dataset ? H5Dclose(id) : H5Aclose(id);
}

const std::string& file_path() {
  static const std::string path = "/dev/shm/aerobpm_fuzz_specimen_content_" + std::to_string(::getpid()) + ".h5";
  return path;
}

// Writes the file the input describes.
void write_file(const Template& t, FuzzedDataProvider& in) {
  const hid_t file = H5Fcreate(file_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check(file >= 0, "cannot create the file in /dev/shm");
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  for (const std::string& g : t.groups)
    if (g != "/" && in.ConsumeIntegralInRange<int>(0, 7) != 1)
      H5Gclose(H5Gcreate2(file, g.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT));
  for (const Object& o : t.objects) write_object(file, lcpl, o, in);
  H5Pclose(lcpl);
  H5Fclose(file);
}

const Template& the_template() {
  static const Template t = [] {
    Template t = read_template(AEROBPM_SPECIMEN_CORPUS "/three_particles.h5");
    // The harness itself: rebuilt from an empty input, the template must load, else no input gets far.
    FuzzedDataProvider none(nullptr, 0);
    write_file(t, none);
    check(load_specimen(file_path()).particles.size() == 3, "the rebuilt template does not load");
    return t;
  }();
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // HDF5's error stacks: the loader reports errors itself
  // HDF5 frees blocks larger than its free lists' limits (each file's metadata cache) to the system, and under
  // ASan every new block costs page faults: kept for reuse, an execution runs several times faster.
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
  std::atexit([] { ::unlink(file_path().c_str()); });
  the_template();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  write_file(the_template(), in);
  refused_or_ok([] { check_specimen(load_specimen(file_path())); });
  return 0;
}
