#pragma once
// [compression] table -> CompressionSpec; every key declared once (key, unit, default, range, meaning).
#include <span>
#include <string>

#include "experiments/compression.hpp"
#include "kernel/io/config.hpp"

namespace aerobpm {

std::span<const ParamSpec> compression_params();
CompressionSpec read_compression_spec(const ConfigTable& root);

}  // namespace aerobpm
