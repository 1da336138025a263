// Every bound config struct: its declared defaults lie in their declared ranges, and an empty config reads as
// the default-constructed struct, bit for bit (the defaults exist once: in the struct).
#include <catch2/catch.hpp>

#include <string>

#include "calibrate/calibration_config.hpp"
#include "calibrate/fidelity_study.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/model.hpp"
#include "specimen/specimen_config.hpp"
#include "tests/same_bits.hpp"

using namespace aerobpm;
using aerobpm::testing::check_same_bits;
using aerobpm::testing::check_same_material;
using aerobpm::testing::check_same_scene;

namespace {
// A default that stands for "no value" (ParamSpec::absent) must not be a valid value, every other one must be.
template <class T>
void check_defaults_in_range(Fields<T> fields, const T& defaults = T{}) {
  visit_fields(fields, defaults, [](const ParamSpec& spec, const auto& v) {
    const double config = static_cast<double>(v) / spec.to_si;
    INFO(spec.key << " = " << config);
    const bool in_range = config >= spec.min && config <= spec.max;
    CHECK(in_range == spec.absent.empty());
  });
}

// The generic reader alone: a table without keys leaves a default struct as it is.
template <class T>
void check_empty_table(Fields<T> fields) {
  T read;
  ConfigTable::parse("", "empty.toml").read(fields, read);
  check_same_bits(fields, read, T{});
}

const ConfigTable& empty() {
  static const ConfigTable t = ConfigTable::parse("", "empty.toml");
  return t;
}
}  // namespace

TEST_CASE("defaults: the model, its laws, contacts, effects and solver", "[config]") {
  check_defaults_in_range(model_material_params());
  check_defaults_in_range(model_scene_params());
  check_defaults_in_range(Fields<AerogelLaw>(AerogelLaw::fields));
  check_defaults_in_range(Fields<AerogelStressYieldLaw>(AerogelStressYieldLaw::fields));
  check_defaults_in_range(Fields<ContactLaw>(ContactLaw::fields));
  check_defaults_in_range(Fields<Effects>(Effects::fields));
  check_defaults_in_range(Fields<Effects>(Effects::fields), ModelSpec{}.effects);
  check_defaults_in_range(Fields<SolverSettings>(SolverSettings::fields));
  check_empty_table(Fields<AerogelStressYieldLaw>(AerogelStressYieldLaw::fields));

  const ModelSpec read = read_model(empty()), ref;
  CHECK(std::holds_alternative<AerogelLaw>(read.bond_law));
  check_same_material(read, ref);
  check_same_scene(read, ref);
  CHECK(ref.break_strain == 0.05);
}

TEST_CASE("defaults: compression, bending, calibration and the study's settings", "[config]") {
  check_defaults_in_range(compression_params());
  check_same_bits(compression_params(), read_compression_spec(empty()), CompressionSpec{});
  check_defaults_in_range(bending_params());
  check_same_bits(bending_params(), read_bending_spec(empty()), BendingSpec{});
  check_defaults_in_range(calibration_params());
  check_defaults_in_range(study_setting_params());
  const std::string curve = std::string(AEROBPM_SOURCE_DIR) + "/configs/curves/alginate_5gL.csv";
  const ConfigTable only_curve = ConfigTable::parse("[calibration]\nmeasured_curve = \"" + curve + "\"\n", "c.toml");
  const CalibrationSpec read = read_calibration_config(only_curve, AerogelLaw{}, "").spec, ref;
  check_same_bits(calibration_params(), read, ref);
  CHECK((read.window.from == ref.window.from && read.window.to == ref.window.to));
}

TEST_CASE("defaults: the specimen generator's tables", "[config]") {
  check_defaults_in_range(top_level_params());
  check_defaults_in_range(cylinder_params());
  check_defaults_in_range(particle_params());
  check_defaults_in_range(bond_params());
  check_defaults_in_range(packing_params());
  check_defaults_in_range(coarse_graining_params());
  check_defaults_in_range(material_params());
  check_empty_table(coarse_graining_params());

  const GeneratorSpec read = parse_generator_spec("", "empty.toml"), ref;
  for (auto fields : {top_level_params(), particle_params(), bond_params(), packing_params()})
    check_same_bits(fields, read, ref);
  check_same_bits(cylinder_params(), read.shape, ref.shape);
  check_same_bits(material_params(), read.material, ref.material);
  CHECK(read.shape.horizontal == ref.shape.horizontal);
  CHECK(read.coarse_graining == ref.coarse_graining);
}
