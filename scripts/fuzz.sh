#!/usr/bin/env bash
# Builds the libFuzzer harnesses of the parsers (tests/fuzz/, clang-14 with ASan + UBSan, in build-fuzz) and runs
# them one after the other, each on a scratch copy of its seed corpus (the repository's corpus is not changed).
# Prints per harness the executions done and the result; exits non-zero if any harness found something.
# Usage: scripts/fuzz.sh [-runs N | -seconds S] [name ...]
#   names: config curve evaluation_log import_csv import_lammps specimen_content (the default set) and specimen
#   (raw HDF5 bytes, which soon reach bugs of libhdf5 itself: docs/fuzzing.md). Default -seconds 60.
#   AEROBPM_FUZZ_BUILD_DIR: build folder (default build-fuzz).
# Findings (crash-*, leak-*, timeout-*, oom-* inputs) and each harness's log are kept in $build/fuzz-runs/<name>/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${AEROBPM_FUZZ_BUILD_DIR:-"$root/build-fuzz"}
limit=(-max_total_time=60)
names=()
while (($#)); do
  case "$1" in
    -runs) limit=(-runs="$2"); shift 2 ;;
    -seconds) limit=(-max_total_time="$2"); shift 2 ;;
    -*) echo "fuzz.sh: unknown option $1 (usage: scripts/fuzz.sh [-runs N | -seconds S] [name ...])" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
((${#names[@]})) || names=(config curve evaluation_log import_csv import_lammps specimen_content)

# clang and libFuzzer, which only the fuzz build needs, installed by setup.sh with the project's packages.
AEROBPM_EXTRA_PACKAGES="clang-14 libfuzzer-14-dev libomp-14-dev ${AEROBPM_EXTRA_PACKAGES:-}" \
AEROBPM_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DAEROBPM_FUZZ=ON -DAEROBPM_TESTS=OFF -DAEROBPM_BENCHMARKS=OFF ${AEROBPM_CMAKE_ARGS:-}" \
  nice -n 10 "$root/scripts/setup.sh" "$build" "${names[@]/#/fuzz_}"

status=0
for n in "${names[@]}"; do
  out="$build/fuzz-runs/$n"
  rm -rf "$out" && mkdir -p "$out/corpus"
  corpus="$root/tests/fuzz/corpus/$n"
  [ "$n" != specimen ] || corpus="$build/tests/fuzz/corpus/specimen"  # HDF5: written by the build, not in git
  cp "$corpus/"* "$out/corpus/"
  start=$SECONDS
  rc=0
  # One process at a time, niced: the machine is shared. A finding stops the run and is saved in $out.
  nice -n 10 "$build/tests/fuzz/fuzz_$n" "${limit[@]}" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$out/" "$out/corpus" > "$out/log.txt" 2>&1 || rc=$?
  seconds=$((SECONDS - start))
  # The final statistics of a run that ended normally, else the last progress line (#executions ...).
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/log.txt" | tail -1)
  [ -n "$runs" ] || runs=$(grep -o '^#[0-9]*' "$out/log.txt" | tail -1 | tr -d '#')
  findings=$(find "$out" -maxdepth 1 \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  result=ok
  if ((rc != 0 || findings > 0)); then result="FOUND (exit $rc, $findings inputs saved): see $out/log.txt"; status=1; fi
  echo "fuzz $n: ${runs:-0} executions in $seconds s ($(( ${runs:-0} / (seconds > 0 ? seconds : 1) )) /s)," \
       "corpus $(ls "$out/corpus" | wc -l) inputs: $result"
done
exit $status
