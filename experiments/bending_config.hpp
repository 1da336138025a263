#pragma once
// [bending] table -> BendingSpec; every key declared once (key, unit, range, meaning), bound to its member.
#include "experiments/bending.hpp"
#include "io/config.hpp"

#include <vector>

namespace aerobpm {

Fields<BendingSpec> bending_params();
BendingSpec read_bending_spec(const ConfigTable& root);
// Announces the test's estimated length (steps and wall time) and refuses one longer than [bending] max_steps,
// naming [bending] punch_speed_mm_s of root (run_length.hpp).
void check_punch_speed(const ConfigTable& root, const std::vector<Specimen>& specimens, const ModelSpec& model,
                       const BendingSpec& spec);

}  // namespace aerobpm
