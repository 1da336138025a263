#pragma once
// A TOML document to edit and write out, e.g. a config derived from another one with some keys replaced (the
// fidelity study's child configs). Reading a config for a run goes through ConfigTable (config.hpp), which
// checks every key; this class only edits.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}  // namespace v3
}  // namespace toml

namespace aerobpm {

class TomlDocument {
 public:
  // Parses a file; syntax errors are reported as ConfigError with file, line and column.
  static TomlDocument load(const std::string& path);
  static TomlDocument parse(std::string_view text, const std::string& source_name);
  TomlDocument(TomlDocument&&) noexcept;
  TomlDocument& operator=(TomlDocument&&) noexcept;
  ~TomlDocument();

  // Sets `key` of the top-level `table` ("" for the root), creating the table when it is missing.
  void set(std::string_view table, std::string_view key, double value);
  void set(std::string_view table, std::string_view key, long value);
  void set(std::string_view table, std::string_view key, bool value);
  void set(std::string_view table, std::string_view key, const std::string& value);
  void set(std::string_view table, std::string_view key, const std::vector<long>& values);
  void erase(std::string_view table, std::string_view key);  // no-op when absent; "a.b": table b inside a
  void erase_table(std::string_view table);
  void erase_if_empty(std::string_view table);  // a top-level table that holds no key
  std::string text() const;

 private:
  explicit TomlDocument(std::unique_ptr<toml::table> root);
  toml::table& table(std::string_view name);
  std::unique_ptr<toml::table> root_;
};

}  // namespace aerobpm
