#pragma once
// [compression] table -> CompressionSpec; every key declared once (key, unit, range, meaning), bound to its member.
#include "experiments/compression.hpp"
#include "kernel/io/config.hpp"

namespace aerobpm {

Fields<CompressionSpec> compression_params();
CompressionSpec read_compression_spec(const ConfigTable& root);

}  // namespace aerobpm
