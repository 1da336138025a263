// Linked into every test program: AEROBPM_PARALLEL_THRESHOLD, if set, replaces kParallelThreshold for the whole
// program. 0 runs every OpenMP loop on all threads however short, which is what the ThreadSanitizer run needs to
// see the loops of small test scenes in parallel (scripts/test.sh, AEROBPM_SANITIZE=thread). Results do not depend
// on the threshold (kernel/parallel.hpp), so every test still holds.
#include <cstdlib>
#include <string>

#include "kernel/parallel.hpp"

namespace {
[[maybe_unused]] const bool threshold_from_environment = [] {
  if (const char* v = std::getenv("AEROBPM_PARALLEL_THRESHOLD")) aerobpm::kParallelThreshold = std::stoull(v);
  return true;
}();
}  // namespace
