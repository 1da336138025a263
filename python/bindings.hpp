#pragma once
// What the binding files of the Python module share: config arguments (a TOML path or a dict), read-only NumPy
// views of C++ memory, and the registration function of each area.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <type_traits>
#include <vector>

#include "io/config.hpp"
#include "kernel/vec3.hpp"

namespace aerobpm::python {

namespace py = pybind11;

// A config argument read: a TOML file, or a dict laid out as the file is (what tomllib.load returns). `path`
// names it in messages ("<dict>" for a dict); relative paths in it are resolved against base_dir (the file's
// folder, or for a dict the base_dir argument, default the working directory).
struct Document {
  ConfigTable root;
  std::string path, base_dir;
  bool from_file = false;
};
Document read_document(const py::object& config, const py::object& base_dir = py::none());
// os.fspath(path) as a string.
std::string path_string(const py::handle& path);

// A read-only array over `data` with the given shape (C order), kept alive by `owner`.
template <class T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array_t<T> a(shape, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
// A property getter: the vector get(object) of a bound T as a read-only view kept alive by the Python object;
// a vector of Vec3 as N x 3.
template <class T, class Get>
auto array_getter(Get get) {
  return [get](py::object self) {
    const auto& v = get(self.cast<const T&>());
    using Element = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<Element, Vec3>) {
      static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
      return view(v.empty() ? nullptr : v.front().data(), {py::ssize_t(v.size()), 3}, self);
    } else if constexpr (std::is_enum_v<Element>) {
      return view(reinterpret_cast<const std::underlying_type_t<Element>*>(v.data()), {py::ssize_t(v.size())}, self);
    } else {
      return view(v.data(), {py::ssize_t(v.size())}, self);
    }
  };
}
// A copy into a new array (for values that are not laid out as an array in C++).
template <class T>
py::array_t<T> copy_of(const std::vector<T>& v) {
  return py::array_t<T>(py::ssize_t(v.size()), v.data());
}

// Bond ends kept as two vectors, as one M x 2 array (a copy).
py::array_t<std::uint32_t> pairs_array(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second);

void bind_errors(py::module_& m);
void bind_specimens(py::module_& m);
void bind_experiments(py::module_& m);
void bind_calibration(py::module_& m);

}  // namespace aerobpm::python
