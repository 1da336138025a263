#pragma once
// [compression] table -> CompressionSpec; every key declared once (key, unit, range, meaning), bound to its member.
#include "experiments/compression.hpp"
#include "io/config.hpp"

#include <string_view>
#include <vector>

namespace aerobpm {

Fields<CompressionSpec> compression_params();
// Refuses a strain grid with fewer than kMinGridPoints points up to max_strain.
inline constexpr double kMinGridPoints = 10.0;
CompressionSpec read_compression_spec(const ConfigTable& root);
// Announces the test's estimated length (steps and wall time) and refuses one longer than [compression]
// max_steps (run_length.hpp); refuses a punch speed that leaves points of the curve without a sample on one of
// the specimens, warns of one that samples it coarsely (compression.hpp). The message names `option` when the
// speed came from one (e.g. "--speed"), else [compression] punch_speed_mm_s of root.
void check_punch_speed(const ConfigTable& root, const std::vector<Specimen>& specimens, const ModelSpec& model,
                       const CompressionSpec& spec, std::string_view option = {});

}  // namespace aerobpm
