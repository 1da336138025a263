// Fuzzes the specimen loader (load_specimen): the input is written to a file of its own in /dev/shm (memory, one
// per process: several fuzzers may run at once) and loaded, as `compress` loads the files its config names.
// Most of what it finds is in libhdf5's decoder of the file format, out of the project's reach: see
// fuzz_specimen_content.cpp for the loader's own checks, and docs/fuzzing.md.
#include <H5Epublic.h>
#include <H5public.h>

#include <cstddef>
#include <cstdint>

#include "specimen/specimen_io.hpp"
#include "tests/fuzz/input_file.hpp"
#include "tests/fuzz/specimen_check.hpp"

using namespace aerobpm;
using aerobpm::fuzz::check_specimen;
using aerobpm::fuzz::refused_or_ok;

namespace {
const aerobpm::fuzz::InputFile input("specimen.h5");
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // HDF5's error stacks: the loader reports errors itself
  // HDF5 frees blocks larger than its free lists' limits (each file's metadata cache) to the system, and under
  // ASan every new block costs page faults: kept for reuse, an execution runs several times faster.
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  input.write(data, size);
  refused_or_ok([] { check_specimen(load_specimen(input.path())); });
  return 0;
}
