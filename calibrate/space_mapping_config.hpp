#pragma once
// [calibration.space_mapping]: the coarse model of output space mapping (space_mapping.hpp):
//   punch_speed_mm_s = 2000.0                     the coarse model's punch
//   max_iterations, xtol_rel                      the mapping's coarse calibrations and its tolerance
//   refine_evaluations, refine_step               the fine model's local search after it
//   [calibration.space_mapping.specimen]          its specimens, as an experiment's [specimen]
// The rest of the coarse model ([model], [compression] but the speed) is the calibration's own.
#include <optional>
#include <string>

#include "calibrate/space_mapping.hpp"
#include "experiments/specimen_source.hpp"
#include "io/config.hpp"

namespace aerobpm {

struct SpaceMappingConfig {
  MappingSpec spec;
  SpecimenSource specimens;
};

// nullopt without the table.
std::optional<SpaceMappingConfig> read_space_mapping(const ConfigTable& calibration, const std::string& base_dir);
std::string describe_space_mapping_keys();

}  // namespace aerobpm
