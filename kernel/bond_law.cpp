#include "kernel/bond_law.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace aerobpm {

namespace {
constexpr BondLawInfo kLaws[] = {
    {BondLawKind::aerogel, AerogelLaw::name, AerogelLaw::params},
    {BondLawKind::aerogel_stress_yield, AerogelStressYieldLaw::name, AerogelStressYieldLaw::params},
    {BondLawKind::linear_elastic, LinearElasticLaw::name, LinearElasticLaw::params},
};
}  // namespace

std::span<const BondLawInfo> bond_laws() { return kLaws; }

const BondLawInfo& bond_law_info(std::string_view name) {
  for (const auto& l : kLaws)
    if (l.name == name) return l;
  std::string known;
  for (const auto& l : kLaws) known += fmt::format("{}'{}'", known.empty() ? "" : ", ", l.name);
  throw std::invalid_argument(fmt::format("unknown bond law '{}' (known: {})", name, known));
}

const BondLawInfo& bond_law_info(BondLawKind kind) {
  for (const auto& l : kLaws)
    if (l.kind == kind) return l;
  throw std::logic_error("unregistered bond law kind");
}

BondLawChoice default_bond_law(std::string_view name) {
  const auto& info = bond_law_info(name);
  return {info.kind, default_values(info.params)};
}

}  // namespace aerobpm
