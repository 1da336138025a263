#pragma once
// Strict reading of TOML configs: every value is checked (type, range) and every key must be known. Errors name
// the file, the key with its table path, the line, the value and what was expected.
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "kernel/params.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace aerobpm {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ConfigTable {
 public:
  // Parses a file; syntax errors are reported with their line and column.
  static ConfigTable load(const std::string& path);
  static ConfigTable parse(std::string_view text, const std::string& source_name);
  // A document built in memory (the Python module's dicts): read and checked as a parsed one, its keys without
  // lines in the messages.
  static ConfigTable adopt(toml::table root, const std::string& source_name);

  bool has(std::string_view key) const;
  double number(std::string_view key) const;  // required
  double number(std::string_view key, double fallback) const;
  long integer(std::string_view key) const;
  long integer(std::string_view key, long fallback) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string(std::string_view key, std::string_view fallback) const;
  std::vector<double> numbers(std::string_view key) const;
  std::vector<std::string> strings(std::string_view key) const;
  // Every declared field of this table into `out`: numbers range-checked in config units and stored in SI,
  // integers read as TOML integers, booleans as booleans. An absent key leaves its member (the default) alone.
  template <class T>
  void read(Fields<std::type_identity_t<T>> fields, T& out) const {
    visit_fields(fields, out, [&](const ParamSpec& spec, auto& member) {
      member = static_cast<std::remove_reference_t<decltype(member)>>(read_value(spec, as_kind(member)));
    });
  }
  // One declared key of each kind; `current` when absent.
  double read_value(const ParamSpec& spec, double current) const;
  long long read_value(const ParamSpec& spec, long long current) const;
  bool read_value(const ParamSpec& spec, bool current) const;
  // An array of values of a declared key, each range-checked in config units, in SI; empty when absent.
  std::vector<double> read_values(const ParamSpec& spec) const;
  // A sub-table; an absent one reads as empty (all defaults).
  ConfigTable table(std::string_view key) const;
  std::vector<ConfigTable> tables(std::string_view key) const;  // an array of tables
  // Throws if a key of this table (or of a sub-table read through it) was never read.
  void finish() const;

  const std::string& source() const;
  std::string where(std::string_view key) const;  // "file: [table] key (line n)"
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  // The whole document as TOML text (to record the config in outputs).
  std::string text() const;

 private:
  struct State;
  ConfigTable(std::shared_ptr<State> state, const toml::table* t, std::string path);
  const toml::node* get(std::string_view key) const;
  std::shared_ptr<State> state_;
  const toml::table* table_;
  std::string path_;
};

}  // namespace aerobpm
