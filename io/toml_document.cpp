#include "io/toml_document.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "io/config.hpp"

namespace aerobpm {

TomlDocument::TomlDocument(std::unique_ptr<toml::table> root) : root_(std::move(root)) {}
TomlDocument::TomlDocument(TomlDocument&&) noexcept = default;
TomlDocument& TomlDocument::operator=(TomlDocument&&) noexcept = default;
TomlDocument::~TomlDocument() = default;

TomlDocument TomlDocument::parse(std::string_view text, const std::string& source_name) {
  try {
    return TomlDocument(std::make_unique<toml::table>(toml::parse(text, source_name)));
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
}

TomlDocument TomlDocument::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the config file", path));
  std::stringstream buf;
  buf << in.rdbuf();
  return parse(buf.str(), path);
}

toml::table& TomlDocument::table(std::string_view name) {
  if (name.empty()) return *root_;
  if (toml::table* t = root_->get_as<toml::table>(name)) return *t;
  if (root_->contains(name))
    throw ConfigError(fmt::format("key {} is not a table and cannot receive keys", name));
  return *root_->insert_or_assign(name, toml::table{}).first->second.as_table();
}

void TomlDocument::set(std::string_view t, std::string_view key, double value) { table(t).insert_or_assign(key, value); }
void TomlDocument::set(std::string_view t, std::string_view key, long value) {
  table(t).insert_or_assign(key, static_cast<std::int64_t>(value));
}
void TomlDocument::set(std::string_view t, std::string_view key, bool value) { table(t).insert_or_assign(key, value); }
void TomlDocument::set(std::string_view t, std::string_view key, const std::string& value) {
  table(t).insert_or_assign(key, value);
}
void TomlDocument::set(std::string_view t, std::string_view key, const std::vector<long>& values) {
  toml::array a;
  for (long v : values) a.push_back(static_cast<std::int64_t>(v));
  table(t).insert_or_assign(key, std::move(a));
}

void TomlDocument::erase(std::string_view t, std::string_view key) {
  toml::table* tab = root_.get();
  while (tab && !t.empty()) {  // a dotted name is a table inside a table
    const std::size_t dot = t.find('.');
    tab = tab->get_as<toml::table>(t.substr(0, dot));
    t = dot == std::string_view::npos ? std::string_view{} : t.substr(dot + 1);
  }
  if (tab) tab->erase(key);
}
void TomlDocument::erase_table(std::string_view t) { root_->erase(t); }
void TomlDocument::erase_if_empty(std::string_view t) {
  if (const toml::table* tab = root_->get_as<toml::table>(t); tab && tab->empty()) root_->erase(t);
}

std::string TomlDocument::text() const {
  std::stringstream s;
  s << toml::toml_formatter(*root_);
  return s.str();
}

}  // namespace aerobpm
