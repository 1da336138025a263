#include "kernel/params.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace aerobpm {

ParamValues default_values(std::span<const ParamSpec> specs) {
  ParamValues v;
  for (const auto& s : specs) v.si.push_back(s.default_value * s.to_si);
  return v;
}

void check_range(const ParamSpec& spec, double value, std::string_view context) {
  if (!(value >= spec.min && value <= spec.max))
    throw std::invalid_argument(fmt::format("{}: {} = {} is outside its valid range [{}, {}] ({})", context,
                                            spec.key, value, spec.min, spec.max, spec.meaning));
}

std::string describe(std::span<const ParamSpec> specs) {
  std::string out = "| key | default | range | meaning |\n|---|---|---|---|\n";
  for (const auto& s : specs)
    out += fmt::format("| `{}` | {} | [{}, {}] | {} |\n", s.key, s.default_value, s.min, s.max, s.meaning);
  return out;
}

}  // namespace aerobpm
