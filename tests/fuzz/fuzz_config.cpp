// Fuzzes the TOML config readers: ConfigTable::parse, then every reader that checks keys, as the commands call
// them: a specimen config (generate), and the tables of an experiment config ([model], [solver], [compression],
// [bending], [calibration], [output]) with finish() refusing unknown keys. [specimen] is left out: its reader
// loads the files the config names. Two promises are checked on what was read:
// - the model written as a model file (model_toml) reads back to the same model;
// - the config as recorded in outputs (ConfigTable::text) parses again (the calibration's fingerprint does).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "calibrate/calibration_config.hpp"
#include "experiments/bending_config.hpp"
#include "experiments/compression_config.hpp"
#include "experiments/experiment_config.hpp"
#include "experiments/model_file.hpp"
#include "io/toml_document.hpp"
#include "specimen/specimen_config.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace aerobpm;
using aerobpm::fuzz::check;
using aerobpm::fuzz::refused_or_ok;

namespace {
// Relative paths resolve as in the bundled calibration configs, so that their measured_curve exists and the keys
// after it are read (the readers only check that the files exist).
const std::string kBaseDir = AEROBPM_SOURCE_DIR "/configs/calibration";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  refused_or_ok([&] { parse_generator_spec(text, "fuzz.toml"); });

  std::optional<ConfigTable> root;
  refused_or_ok([&] { root = ConfigTable::parse(text, "fuzz.toml"); });
  if (!root) return 0;
  BondLaw law;
  refused_or_ok([&] {
    const ModelSpec model = read_model(*root);
    law = model.bond_law;
    const std::string written = model_toml(model);
    std::optional<ModelSpec> again;
    refused_or_ok([&] { again = read_model(ConfigTable::parse(written, "model.toml")); });
    check(again.has_value(), "a model written by model_toml is refused by read_model");
    check(model_toml(*again) == written, "a model written by model_toml reads back as another model");
  });
  refused_or_ok([&] { read_compression_spec(*root); });
  refused_or_ok([&] { read_bending_spec(*root); });
  refused_or_ok([&] { read_calibration_config(*root, law, kBaseDir); });
  refused_or_ok([&] { read_output_spec(*root, kBaseDir, "fuzz.toml", ""); });
  refused_or_ok([&] { root->finish(); });

  bool reparsed = false;
  refused_or_ok([&] {
    TomlDocument::parse(root->text(), "recorded.toml");
    reparsed = true;
  });
  check(reparsed, "the config as recorded (ConfigTable::text) does not parse again");
  return 0;
}
