#pragma once
// [bending] table -> BendingSpec; every key declared once (key, unit, range, meaning), bound to its member.
#include "experiments/bending.hpp"
#include "io/config.hpp"

namespace aerobpm {

Fields<BendingSpec> bending_params();
BendingSpec read_bending_spec(const ConfigTable& root);

}  // namespace aerobpm
