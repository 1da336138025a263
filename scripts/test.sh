#!/usr/bin/env bash
# Sets everything up (Debian packages, Release build) and runs the default test suite: every test except those
# labelled "slow". Extra arguments go to ctest (e.g. -L slow to run only the slow ones, -R bond to filter).
#   AEROBPM_BUILD_DIR   build folder (default: build)
#   AEROBPM_SANITIZE=1  build and test with AddressSanitizer + UndefinedBehaviorSanitizer (in build-asan)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${AEROBPM_BUILD_DIR:-"$root/build"}
if [ "${AEROBPM_SANITIZE:-0}" = 1 ]; then
  build=${AEROBPM_BUILD_DIR:-"$root/build-asan"}
  export AEROBPM_CMAKE_ARGS="-DAEROBPM_SANITIZE=ON -DAEROBPM_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo ${AEROBPM_CMAKE_ARGS:-}"
fi
"$root/scripts/setup.sh" "$build"
cd "$build"
# Two tests at a time, one OpenMP thread each: on two cores this keeps every core busy without oversubscribing
# (tests that need several threads set them themselves).
label_args=(-LE slow)
for a in "$@"; do [[ "$a" == -L* ]] && label_args=(); done
OMP_NUM_THREADS=1 ctest --output-on-failure -j2 "${label_args[@]}" "$@"
