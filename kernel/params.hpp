#pragma once
// One declaration per model parameter: config key (unit in the name), SI conversion, default, valid range and
// meaning. Config validation, --help text and the parameter tables in docs/ are all generated from these.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace aerobpm {

struct ParamSpec {
  std::string_view key;      // e.g. "yield_strain", "youngs_modulus_MPa"
  double to_si;              // SI value = config value * to_si
  double default_value;      // in config units
  double min, max;           // valid closed range, in config units
  std::string_view meaning;  // one line
};

// Values of a declared parameter set in SI, in declaration order.
struct ParamValues {
  std::vector<double> si;
  double operator[](std::size_t k) const { return si[k]; }
};

ParamValues default_values(std::span<const ParamSpec> specs);
// Throws std::invalid_argument naming the key, the value and the range when out of range (config units).
void check_range(const ParamSpec& spec, double config_value, std::string_view context);
// A Markdown table of the declarations (for --help and docs).
std::string describe(std::span<const ParamSpec> specs);

}  // namespace aerobpm
