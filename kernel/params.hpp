#pragma once
// One declaration per config key, bound to the struct member it fills: the key (unit in the name), the SI
// conversion, the valid range and the meaning. Reading a table, its --help and docs/ key table, writing it back
// as TOML and the calibration's parameter vector all go through these declarations. The defaults are the
// struct's own default member initialisers, read from a default-constructed struct, so each is written once.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace aerobpm {

struct ParamSpec {
  std::string_view key;      // e.g. "yield_strain", "youngs_modulus_MPa"
  double to_si;              // SI value = config value * to_si
  double min, max;           // valid closed range, in config units
  std::string_view meaning;  // one line
  // For a key whose default is no value at all (an infinite limit, a count of 0 that means "not given"): what
  // leaving the key out means, shown as its default. Such a default lies outside the range. Empty otherwise.
  std::string_view absent = {};
};

// Config units as factors to SI. A default written `26.0 * units::mm` is bit for bit what reading 26 from a key
// in mm gives.
namespace units {
inline constexpr double mm = 1e-3, um = 1e-6, MPa = 1e6, GPa = 1e9, mm_per_s = 1e-3;
}

// A boolean key.
constexpr ParamSpec flag(std::string_view key, std::string_view meaning) { return {key, 1.0, 0.0, 1.0, meaning}; }

// The member a declaration fills. The alternatives are fundamental types, so that std::size_t and std::uint64_t
// each match exactly one of them on every platform.
template <class T>
using FieldMember =
    std::variant<double T::*, int T::*, long T::*, unsigned long T::*, unsigned long long T::*, bool T::*>;

template <class T>
struct Field {
  ParamSpec spec;
  FieldMember<T> member;
};

template <class T>
using Fields = std::span<const Field<T>>;

// One table's declarations from several arrays (its own keys and keys it shares with other tables), in order.
template <class T, std::size_t... N>
constexpr std::array<Field<T>, (N + ...)> joined(const std::array<Field<T>, N>&... parts) {
  std::array<Field<T>, (N + ...)> out{};
  auto next = out.begin();
  ((next = std::copy(parts.begin(), parts.end(), next)), ...);
  return out;
}

// The three kinds of value a key holds; a member's value as its kind (integers as long long).
template <class V>
auto as_kind(V v) {
  if constexpr (std::is_same_v<V, bool> || std::is_floating_point_v<V>) return v;
  else return static_cast<long long>(v);
}

// Calls f(spec, member) with a reference to the member each declaration binds, in declaration order.
template <class T, class Object, class F>
void visit_fields(Fields<T> fields, Object& object, F&& f) {
  for (const Field<T>& field : fields) std::visit([&](auto member) { f(field.spec, object.*member); }, field.member);
}

// A field's value in SI as a double, and setting it (a law's coefficients as the calibration's parameter vector).
template <class T>
double get_si(const Field<T>& field, const T& object) {
  return std::visit([&](auto member) { return static_cast<double>(object.*member); }, field.member);
}
template <class T>
void set_si(const Field<T>& field, T& object, double si) {
  std::visit([&](auto member) { object.*member = static_cast<std::remove_reference_t<decltype(object.*member)>>(si); },
             field.member);
}

// A command-line option that stands for a declared key: its value checked against the key's range (config
// units) and returned in SI. Throws std::invalid_argument naming the option, the key and the range.
double option_value(const ParamSpec& spec, double value, std::string_view option);
// The same for an integer key, from the option's text: the whole text must be an integer in the range (a value
// beyond 64 bits or with a fraction is refused, not wrapped or rounded).
long long option_integer(const ParamSpec& spec, std::string_view text, std::string_view option);
// The declaration of `key` among fields (std::logic_error if there is none: a programming error).
template <class T>
const Field<T>& declared_field(Fields<T> fields, std::string_view key) {
  for (const Field<T>& f : fields)
    if (f.spec.key == key) return f;
  throw std::logic_error("no declaration of " + std::string(key));
}
template <class T>
const ParamSpec& declared(Fields<T> fields, std::string_view key) {
  return declared_field(fields, key).spec;
}

// One row of a key table (--help, docs/): the key, its default, its range and its meaning as text.
struct KeyRow {
  std::string key, default_text, range, meaning;
};
KeyRow key_row(const ParamSpec& spec, double si_default);
KeyRow key_row(const ParamSpec& spec, long long default_value);
KeyRow key_row(const ParamSpec& spec, bool default_value);
// A key that is not a single number (a path, a list, a table), each read by its own code: documented only.
struct KeyDoc {
  std::string_view key, accepts, meaning;
};
KeyRow key_row(const KeyDoc& doc, std::string default_text);
// A Markdown table of the rows, with its header.
std::string key_table(std::span<const KeyRow> rows);

template <class T>
std::vector<KeyRow> key_rows(Fields<std::type_identity_t<T>> fields, const T& defaults) {
  std::vector<KeyRow> rows;
  visit_fields(fields, defaults,
               [&](const ParamSpec& spec, const auto& v) { rows.push_back(key_row(spec, as_kind(v))); });
  return rows;
}
// The key table of a struct's fields; the defaults are those of `defaults` (by default T{}).
template <class T>
std::string describe(Fields<std::type_identity_t<T>> fields, const T& defaults) {
  return key_table(key_rows(fields, defaults));
}
template <class T>
std::string describe(Fields<T> fields) {
  return describe(fields, T{});
}

// A TOML value whose reading back (value * to_si) gives the SI value bit for bit (where one does): a DEM run is
// chaotic, so a model rounded in its last digits does not reproduce its curve. The shortest such decimal.
std::string toml_value(const ParamSpec& spec, double si);
std::string toml_value(const ParamSpec& spec, long long value);
std::string toml_value(const ParamSpec& spec, bool value);

// "key = value" lines of every field of object.
template <class T>
std::string to_toml(Fields<std::type_identity_t<T>> fields, const T& object) {
  std::string out;
  visit_fields(fields, object, [&](const ParamSpec& spec, const auto& v) {
    out += std::string(spec.key) + " = " + toml_value(spec, as_kind(v)) + "\n";
  });
  return out;
}

}  // namespace aerobpm
