#include "kernel/bond_law.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <optional>
#include <stdexcept>

namespace aerobpm {

std::string_view bond_law_name(const BondLaw& law) {
  return std::visit([](const auto& l) { return l.name; }, law);
}

std::vector<std::string_view> bond_law_names() {
  std::vector<std::string_view> names;
  for_each_bond_law([&](auto law) { names.push_back(law.name); });
  return names;
}

BondLaw bond_law_named(std::string_view name) {
  std::optional<BondLaw> found;
  for_each_bond_law([&](auto law) {
    if (law.name == name) found = law;
  });
  if (!found)
    throw std::invalid_argument(
        fmt::format("unknown bond law '{}' (known: '{}')", name, fmt::join(bond_law_names(), "', '")));
  return *found;
}

std::size_t parameter_count(const BondLaw& law) {
  return std::visit([](const auto& l) { return l.fields.size(); }, law);
}

const ParamSpec& parameter_spec(const BondLaw& law, std::size_t k) {
  return std::visit([k](const auto& l) -> const ParamSpec& { return l.fields.at(k).spec; }, law);
}

double parameter(const BondLaw& law, std::size_t k) {
  return std::visit([k](const auto& l) { return get_si(l.fields.at(k), l); }, law);
}

bool acts_in_unloading(const BondLaw& law, std::size_t k) {
  return std::visit([k](const auto& l) { return l.fields.at(k).spec.key == l.unloading_field; }, law);
}

void set_parameter(BondLaw& law, std::size_t k, double si) {
  std::visit([k, si](auto& l) { set_si(l.fields.at(k), l, si); }, law);
}

}  // namespace aerobpm
