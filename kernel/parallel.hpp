#pragma once
#include <cstddef>

namespace aerobpm {
// Loops shorter than this run serially: below it an OpenMP fork/join costs more than the work, and on a busy
// machine a barrier waiting for a descheduled thread costs milliseconds. Results do not depend on it (every
// parallel loop writes per-item slots or uses order-independent min/max/integer reductions); the thread-count
// tests set it to 0 so that small scenes really run on several threads.
inline std::size_t kParallelThreshold = 4096;
}  // namespace aerobpm
