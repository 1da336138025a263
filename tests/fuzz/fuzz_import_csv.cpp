// Fuzzes the CSV importer: read_csv_packing, then build_imported_specimen, as `aerobpm import --csv` calls them, with
// the material of configs/specimens/cg_300.toml and the default options (bonds by the config's distance when the
// files hold none). The input is the particles file up to its first NUL byte, and the bonds file after it; an
// input without a NUL byte has no bonds file. Both are written to /dev/shm, as the importer reads paths.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "specimen/specimen_config.hpp"
#include "tests/fuzz/import_check.hpp"
#include "tests/fuzz/input_file.hpp"

using namespace aerobpm;
using aerobpm::fuzz::InputFile;

namespace {
const InputFile particles("particles.csv"), bonds("bonds.csv");
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const GeneratorSpec config = load_generator_spec(AEROBPM_SOURCE_DIR "/configs/specimens/cg_300.toml");
  const std::uint8_t* separator = std::find(data, data + size, std::uint8_t{0});
  const bool with_bonds = separator != data + size;
  particles.write(data, static_cast<std::size_t>(separator - data));
  if (with_bonds) bonds.write(separator + 1, static_cast<std::size_t>(data + size - separator - 1));
  const ImportOptions options;
  aerobpm::fuzz::refused_naming({particles.path(), bonds.path()}, [&] {
    aerobpm::fuzz::check_build(read_csv_packing(particles.path(), with_bonds ? bonds.path() : "", options), config,
                               options);
  });
  return 0;
}
