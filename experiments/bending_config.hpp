#pragma once
// [bending] table -> BendingSpec; every key declared once.
#include <span>

#include "experiments/bending.hpp"
#include "kernel/io/config.hpp"

namespace aerobpm {

std::span<const ParamSpec> bending_params();
BendingSpec read_bending_spec(const ConfigTable& root);

}  // namespace aerobpm
