#include "io/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace aerobpm {

struct ConfigTable::State {
  std::string source;
  toml::table root;
  std::set<std::string> used;   // "path.key" of every key read
  std::set<std::string> asked;  // "path.key" of every key looked for, given or not: the keys the reader knows
  const toml::table empty;
};

namespace {
std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}
const char* type_name(const toml::node& n) {
  if (n.is_string()) return "a string";
  if (n.is_integer() || n.is_floating_point()) return "a number";
  if (n.is_boolean()) return "a boolean";
  if (n.is_table()) return "a table";
  if (n.is_array()) return "an array";
  return "a date/time";
}
}  // namespace

ConfigTable::ConfigTable(std::shared_ptr<State> s, const toml::table* t, std::string path)
    : state_(std::move(s)), table_(t), path_(std::move(path)) {}

ConfigTable ConfigTable::parse(std::string_view text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  return adopt(std::move(root), source_name);
}

ConfigTable ConfigTable::adopt(toml::table root, const std::string& source_name) {
  auto s = std::make_shared<State>();
  s->source = source_name;
  s->root = std::move(root);
  const toml::table* t = &s->root;
  return ConfigTable(std::move(s), t, "");
}

ConfigTable ConfigTable::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the config file", path));
  std::stringstream buf;
  buf << in.rdbuf();
  return parse(buf.str(), path);
}

std::string ConfigTable::where(std::string_view key) const {
  const toml::node* n = table_->get(key);
  const std::string table = path_.empty() ? "" : fmt::format("[{}] ", path_);
  if (n && n->source().begin.line > 0)
    return fmt::format("{}: {}{} (line {})", state_->source, table, key, n->source().begin.line);
  return fmt::format("{}: {}{}", state_->source, table, key);
}

void ConfigTable::fail(std::string_view key, const std::string& message) const {
  throw ConfigError(fmt::format("{}: {}", where(key), message));
}

const toml::node* ConfigTable::get(std::string_view key) const {
  state_->asked.insert(join(path_, key));
  const toml::node* n = table_->get(key);
  if (n) state_->used.insert(join(path_, key));
  return n;
}

const std::string& ConfigTable::source() const { return state_->source; }

bool ConfigTable::has(std::string_view key) const {
  state_->asked.insert(join(path_, key));
  return table_->contains(key);
}

double ConfigTable::number(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "required key is missing (a number)");
  std::optional<double> v;
  if (n->is_integer()) v = static_cast<double>(*n->value<std::int64_t>());
  else if (n->is_floating_point()) v = *n->value<double>();
  if (!v) fail(key, fmt::format("expected a number, found {}", type_name(*n)));
  if (!std::isfinite(*v)) fail(key, fmt::format("expected a finite number, found {}", *v));
  return *v;
}
double ConfigTable::number(std::string_view key, double fallback) const { return has(key) ? number(key) : fallback; }

long ConfigTable::integer(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "required key is missing (an integer)");
  if (!n->is_integer()) fail(key, fmt::format("expected an integer, found {}", type_name(*n)));
  return static_cast<long>(*n->value<std::int64_t>());
}
long ConfigTable::integer(std::string_view key, long fallback) const { return has(key) ? integer(key) : fallback; }

bool ConfigTable::boolean(std::string_view key, bool fallback) const {
  if (!has(key)) return fallback;
  const toml::node* n = get(key);
  if (!n->is_boolean()) fail(key, fmt::format("expected true or false, found {}", type_name(*n)));
  return *n->value<bool>();
}

std::string ConfigTable::string(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "required key is missing (a string)");
  if (!n->is_string()) fail(key, fmt::format("expected a string, found {}", type_name(*n)));
  return *n->value<std::string>();
}
std::string ConfigTable::string(std::string_view key, std::string_view fallback) const {
  return has(key) ? string(key) : std::string(fallback);
}

std::vector<double> ConfigTable::numbers(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "required key is missing (an array of numbers)");
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array of numbers, found {}", type_name(*n)));
  std::vector<double> out;
  for (const auto& e : *a) {
    if (e.is_integer()) out.push_back(static_cast<double>(*e.value<std::int64_t>()));
    else if (e.is_floating_point()) out.push_back(*e.value<double>());
    else fail(key, fmt::format("expected an array of numbers, found an element that is {}", type_name(e)));
  }
  return out;
}

std::vector<std::string> ConfigTable::strings(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) fail(key, "required key is missing (an array of strings)");
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array of strings, found {}", type_name(*n)));
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, fmt::format("expected an array of strings, found an element that is {}", type_name(e)));
    out.push_back(*e.value<std::string>());
  }
  return out;
}

namespace {
template <class V>
void require_in_range(const ConfigTable& t, const ParamSpec& spec, V v) {
  if (!(static_cast<double>(v) >= spec.min && static_cast<double>(v) <= spec.max))
    t.fail(spec.key, fmt::format("value {} is outside the valid range [{}, {}] ({})", v, spec.min, spec.max,
                                 spec.meaning));
}
}  // namespace

double ConfigTable::read_value(const ParamSpec& spec, double current) const {
  if (!has(spec.key)) return current;
  const double v = number(spec.key);
  require_in_range(*this, spec, v);
  return v * spec.to_si;
}

long long ConfigTable::read_value(const ParamSpec& spec, long long current) const {
  if (!has(spec.key)) return current;
  const long long v = integer(spec.key);
  require_in_range(*this, spec, v);
  return v;
}

bool ConfigTable::read_value(const ParamSpec& spec, bool current) const { return boolean(spec.key, current); }

std::vector<double> ConfigTable::read_values(const ParamSpec& spec) const {
  if (!has(spec.key)) return {};
  std::vector<double> values = numbers(spec.key);
  for (double& v : values) {
    require_in_range(*this, spec, v);
    v *= spec.to_si;
  }
  return values;
}

ConfigTable ConfigTable::table(std::string_view key) const {
  const toml::node* n = get(key);
  if (!n) return ConfigTable(state_, &state_->empty, join(path_, key));
  const toml::table* t = n->as_table();
  if (!t) fail(key, fmt::format("expected a table, found {}", type_name(*n)));
  return ConfigTable(state_, t, join(path_, key));
}

std::vector<ConfigTable> ConfigTable::tables(std::string_view key) const {
  std::vector<ConfigTable> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array of tables ([[{}]]), found {}", key, type_name(*n)));
  std::size_t k = 0;
  for (const auto& e : *a) {
    const toml::table* t = e.as_table();
    if (!t) fail(key, "expected an array of tables");
    out.push_back(ConfigTable(state_, t, fmt::format("{}[{}]", join(path_, key), k++)));
  }
  return out;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The known key of the same table nearest to an unknown one, if it is near enough to be a misspelling (at most a
// third of its letters changed): " Did you mean 'seed'?".
std::string suggestion(const std::set<std::string>& known, const std::string& table, std::string_view key) {
  const std::string prefix = table.empty() ? "" : table + ".";
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, key.size() / 3) + 1;
  for (const std::string& k : known) {
    if (!k.starts_with(prefix)) continue;
    const std::string_view name = std::string_view(k).substr(prefix.size());
    if (name.find('.') != std::string_view::npos) continue;  // a key of a table within
    if (const std::size_t d = edit_distance(key, name); d < best_distance) best = name, best_distance = d;
  }
  return best.empty() ? "" : fmt::format(" Did you mean '{}'?", best);
}
}  // namespace

void ConfigTable::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string full = join(path_, k.str());
    if (!state_->used.count(full))
      throw ConfigError(fmt::format("{}: unknown key.{} (See --help for the known keys.)", where(k.str()),
                                    suggestion(state_->asked, path_, k.str())));
    if (const toml::table* t = v.as_table()) ConfigTable(state_, t, full).finish();
    if (const toml::array* a = v.as_array()) {
      std::size_t idx = 0;
      for (const auto& e : *a)
        if (const toml::table* t = e.as_table()) ConfigTable(state_, t, fmt::format("{}[{}]", full, idx++)).finish();
    }
  }
}

std::string ConfigTable::text() const {
  std::stringstream s;
  s << toml::toml_formatter(state_->root);
  return s.str();
}

}  // namespace aerobpm
