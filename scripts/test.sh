#!/usr/bin/env bash
# Sets everything up (Debian packages, Release build) and runs the default test suite: every test except those
# labelled "slow". Extra arguments go to ctest (e.g. -L slow to run only the slow ones, -R bond to filter, -L
# kernel_tests for one test program's tests).
#   AEROBPM_BUILD_DIR        build folder (default: build)
#   AEROBPM_SANITIZE=1       build and test with AddressSanitizer + UndefinedBehaviorSanitizer (GCC, in build-asan)
#   AEROBPM_SANITIZE=thread  build and test with ThreadSanitizer (clang-14 with LLVM's libomp and its Archer tool,
#                            in build-tsan), OpenMP loops on two threads: docs/testing.md
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${AEROBPM_BUILD_DIR:-"$root/build"}
threads=1
targets=()
case "${AEROBPM_SANITIZE:-0}" in
  0) ;;
  1)
    build=${AEROBPM_BUILD_DIR:-"$root/build-asan"}
    export AEROBPM_CMAKE_ARGS="-DAEROBPM_SANITIZE=ON -DAEROBPM_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo ${AEROBPM_CMAKE_ARGS:-}"
    ;;
  thread)
    build=${AEROBPM_BUILD_DIR:-"$root/build-tsan"}
    export AEROBPM_EXTRA_PACKAGES="clang-14 libomp-14-dev ${AEROBPM_EXTRA_PACKAGES:-}"
    export AEROBPM_CMAKE_ARGS="-DAEROBPM_TSAN=ON -DAEROBPM_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 ${AEROBPM_CMAKE_ARGS:-}"
    # libomp's barriers, locks and reductions are invisible to TSan; Archer (an OpenMP tool libomp loads) reports
    # them to it. Without it every parallel loop is a false race; the accesses inside libomp itself, which is not
    # instrumented, are ignored. A report fails the test (exit code 66).
    export OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so
    export TSAN_OPTIONS="exitcode=66 halt_on_error=1 ignore_noninstrumented_modules=1 ${TSAN_OPTIONS:-}"
    threads=2  # a parallel loop on one thread has no race to find
    export AEROBPM_PARALLEL_THRESHOLD=0  # nor one that runs serially because it is short (tests/test_environment.cpp)
    # What TSan checks unless told otherwise: the programs that run threads of their own (docs/testing.md).
    targets=(kernel_tests specimen_tests experiment_tests)
    ;;
  *) echo "test.sh: AEROBPM_SANITIZE=${AEROBPM_SANITIZE} (use 1: ASan + UBSan, or thread: TSan)" >&2; exit 2 ;;
esac
"$root/scripts/setup.sh" "$build" "${targets[@]}"
cd "$build"
# Two tests at a time, one OpenMP thread each: on two cores this keeps every core busy without oversubscribing
# (tests that need several threads set them themselves).
export OMP_NUM_THREADS=$threads
if [ "${AEROBPM_SANITIZE:-0}" = thread ] && (($# == 0)); then
  # The kernel's tests, then the thread-count tests of the generator and of the ensembles.
  status=0
  ctest --output-on-failure -j2 -L kernel_tests || status=$?
  ctest --output-on-failure -j2 -L 'specimen_tests|experiment_tests' -R 'thread|ensemble' || status=$?
  exit $status
fi
label_args=(-LE slow)
for a in "$@"; do [[ "$a" == *slow* ]] && label_args=(); done  # the arguments choose about the slow ones
ctest --output-on-failure -j2 "${label_args[@]}" "$@"
