// Config arguments: a TOML file read as the command line reads it, or a dict turned into the same TOML document
// (tables, arrays, arrays of tables, strings, integers, floats, booleans), so that both are checked by the same
// declarations and give the same messages.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <memory>

#include "experiments/specimen_source.hpp"
#include "python/bindings.hpp"

namespace aerobpm::python {

namespace {

constexpr const char* kDictSource = "<dict>";

[[noreturn]] void not_toml(const std::string& where, const py::handle& value) {
  throw ConfigError(fmt::format("{}: {}: a Python {} is not a TOML value (a dict, list, str, int, float or bool)",
                                kDictSource, where, py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

std::string key_path(const std::string& table, const std::string& key) {
  return table.empty() ? key : fmt::format("[{}] {}", table, key);
}

toml::table table_of(const py::dict& d, const std::string& path);

// One value; `where` names it in an error, `path` is its table path when it is a table.
std::unique_ptr<toml::node> node_of(const py::handle& v, const std::string& where, const std::string& path) {
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, numpy.attr("bool_")))
    return std::make_unique<toml::value<bool>>(v.cast<bool>());
  if (py::isinstance<py::int_>(v) || py::isinstance(v, numpy.attr("integer")))
    return std::make_unique<toml::value<std::int64_t>>(v.cast<std::int64_t>());
  if (py::isinstance<py::float_>(v) || py::isinstance(v, numpy.attr("floating")))
    return std::make_unique<toml::value<double>>(v.cast<double>());
  if (py::isinstance<py::str>(v)) return std::make_unique<toml::value<std::string>>(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) return std::make_unique<toml::table>(table_of(v.cast<py::dict>(), path));
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::isinstance(v, numpy.attr("ndarray"))) {
    auto a = std::make_unique<toml::array>();
    std::size_t k = 0;
    for (const py::handle e : v) {
      const std::string item = fmt::format("{}[{}]", path, k++);
      std::unique_ptr<toml::node> n = node_of(e, where, item);
      n->visit([&](auto&& node) { a->push_back(std::move(node)); });
    }
    return a;
  }
  not_toml(where, v);
}

toml::table table_of(const py::dict& d, const std::string& path) {
  toml::table t;
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k)) not_toml(key_path(path, py::repr(k).cast<std::string>()) + " (a key)", k);
    const std::string key = k.cast<std::string>();
    std::unique_ptr<toml::node> n = node_of(v, key_path(path, key), path.empty() ? key : path + "." + key);
    n->visit([&](auto&& node) { t.insert_or_assign(key, std::move(node)); });
  }
  return t;
}

}  // namespace

std::string path_string(const py::handle& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

Document read_document(const py::object& config, const py::object& base_dir) {
  if (py::isinstance<py::dict>(config)) {
    const std::string dir = base_dir.is_none() ? std::filesystem::current_path().string() : path_string(base_dir);
    return {ConfigTable::adopt(table_of(config.cast<py::dict>(), ""), kDictSource), kDictSource, dir, false};
  }
  const std::string path = path_string(config);
  return {ConfigTable::load(path), path, folder_of(path), true};
}

}  // namespace aerobpm::python
