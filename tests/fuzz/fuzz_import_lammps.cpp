// Fuzzes the LAMMPS data-file importer: read_lammps_data, then build_imported_specimen, as `aerobpm import --lammps`
// calls them, with the material of configs/specimens/cg_300.toml and the default options (the atom style from the
// Atoms section's comment, bonds by the config's distance when the file holds none). The input is the data file,
// written to /dev/shm, as the importer reads a path.
#include <cstddef>
#include <cstdint>

#include "specimen/specimen_config.hpp"
#include "tests/fuzz/import_check.hpp"
#include "tests/fuzz/input_file.hpp"

using namespace aerobpm;
using aerobpm::fuzz::InputFile;

namespace {
const InputFile input("packing.data");
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const GeneratorSpec config = load_generator_spec(AEROBPM_SOURCE_DIR "/configs/specimens/cg_300.toml");
  input.write(data, size);
  const ImportOptions options;
  aerobpm::fuzz::refused_naming({input.path()}, [&] {
    aerobpm::fuzz::check_build(read_lammps_data(input.path(), options), config, options);
  });
  return 0;
}
