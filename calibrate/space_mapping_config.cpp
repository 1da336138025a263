#include "calibrate/space_mapping_config.hpp"

#include <array>

namespace aerobpm {

namespace {
constexpr std::array<Field<MappingSpec>, 6> kMapping{{
    {{"punch_speed_mm_s", units::mm_per_s, 1e-6, 1e6, "the coarse model's punch speed"}, &MappingSpec::punch_speed},
    {{"max_iterations", 1.0, 1, 50, "coarse calibrations; each but the last followed by n + 1 fine runs"},
     &MappingSpec::max_iterations},
    {{"xtol_rel", 1.0, 0.0, 1.0, "converged when no fitted parameter moves by more than this (relative)"},
     &MappingSpec::xtol_rel},
    {{"jacobian_step", 1.0, 1e-4, 0.5, "the correction's slopes: each parameter moved by this (relative)"},
     &MappingSpec::jacobian_step},
    {{"refine_evaluations", 1.0, 5, 1e6, "the fine model's local search after the mapping: its budget"},
     &MappingSpec::refine_evaluations},
    {{"refine_step", 1.0, 1e-6, 10.0, "its first simplex: each coordinate x (1 + refine_step)"},
     &MappingSpec::refine_step},
}};
constexpr KeyDoc kSpecimen{"specimen", "table", "the coarse model's specimens (an experiment's [specimen])"};
}  // namespace

std::optional<SpaceMappingConfig> read_space_mapping(const ConfigTable& calibration, const std::string& base) {
  if (!calibration.has("space_mapping")) return std::nullopt;
  const ConfigTable t = calibration.table("space_mapping");
  if (calibration.has("curve"))
    calibration.fail("curve", "[calibration.space_mapping] corrects the measured curve alone: it does not combine "
                              "with [[calibration.curve]] (run the joint calibration directly)");
  if (!t.has(kSpecimen.key))
    t.fail(kSpecimen.key, "the coarse model needs its specimens: give [calibration.space_mapping.specimen] with "
                          "config and seeds (or files), as an experiment's [specimen]");
  SpaceMappingConfig c;
  t.read(kMapping, c.spec);
  c.specimens = read_specimen_source(t, base);
  return c;
}

std::string describe_space_mapping_keys() {
  std::vector<KeyRow> rows = key_rows(kMapping, MappingSpec{});
  rows.push_back(key_row(kSpecimen, "(required)"));
  return "\n[calibration.space_mapping] (a coarse model searches, the calibration's model refines)\n" +
         key_table(rows);
}

}  // namespace aerobpm
