#!/usr/bin/env bash
# Outputs are never lost or half-written, and one run owns its output folder:
#  1. an overwrite that fails (file size limit, as on a full disk) leaves the previous specimen intact, removes
#     its temporary file and names the path and the system's reason; no crash at exit;
#  2. a second run into a folder in use refuses at once and names the holder; after the holder is killed
#     (kill -9), its stale lock is taken over;
#  3. an output that is a file is refused before any specimen is made;
#  4. a calibration budget no larger than the first simplex is refused with the key's name.
#   output_safety_test.sh AEROBPM SOURCE_DIR
set -euo pipefail
aerobpm=$1
src=$2
work=$(mktemp -d)
trap 'kill -9 $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
# Runs a command that must be refused (exit code 1), its output in LOG.
must_refuse() {
  local log=$1 rc=0
  shift
  "$@" > "$log" 2>&1 || rc=$?
  [ "$rc" -eq 1 ] || { cat "$log"; fail "$* should exit with 1, got $rc"; }
}

# 1. A failed overwrite.
"$aerobpm" generate "$src/configs/specimens/cg_300.toml" -o "$work/s.h5" > /dev/null 2>&1
cp "$work/s.h5" "$work/before.h5"
rc=0
(trap '' XFSZ; ulimit -f 16; "$aerobpm" generate "$src/configs/specimens/cg_300.toml" --seed 2 -o "$work/s.h5") \
  > "$work/full.out" 2> "$work/full.err" || rc=$?
cat "$work/full.err"
[ "$rc" -eq 1 ] || fail "a failed write should exit with 1, got $rc"
grep -q "s.h5" "$work/full.err" || fail "the error does not name the file"
grep -qi "file too large" "$work/full.err" || fail "the error does not give the system's reason"
cmp -s "$work/s.h5" "$work/before.h5" || fail "the previous specimen was changed"
[ -z "$(ls "$work" | grep tmp)" ] || fail "a temporary file was left: $(ls "$work")"

# 2. A folder in use, then a stale lock.
"$aerobpm" compress "$src/tests/data/compress_small.toml" -o "$work/run" --speed 200 > "$work/first.log" 2>&1 &
first=$!
for _ in $(seq 100); do [ -s "$work/run/.aerobpm.lock" ] && break; sleep 0.1; done
must_refuse "$work/second.log" "$aerobpm" compress "$src/tests/data/compress_small.toml" -o "$work/run"
grep -q "in use by aerobpm compress" "$work/second.log" || fail "the second run does not name the holder"
grep -q "pid $first" "$work/second.log" || fail "the second run does not name the holder's pid"
kill -9 "$first"; wait "$first" 2>/dev/null || true
echo partial > "$work/run/compression.csv.tmp999999"  # as a run killed while writing leaves it
"$aerobpm" compress "$src/tests/data/compress_small.toml" -o "$work/run" > "$work/third.log" 2>&1 \
  || { cat "$work/third.log"; fail "the lock of a killed run was not taken over"; }
[ -s "$work/run/compression.csv" ] || fail "no curve after the takeover"
[ ! -e "$work/run/compression.csv.tmp999999" ] || fail "the killed run's temporary file was not removed"

# 3. An output that is a file, refused before any specimen is made.
touch "$work/a_file"
must_refuse "$work/file.log" "$aerobpm" compress "$src/tests/data/compress_small.toml" -o "$work/a_file"
grep -q "a_file: the output folder is a file" "$work/file.log" || fail "no clear message for an output file"
if grep -q "specimen 1" "$work/file.log"; then fail "a specimen was made before the output was checked"; fi

# 4. A calibration budget within the first simplex.
sed 's/^max_evaluations = .*/max_evaluations = 3/' "$src/tests/data/calibrate_resume.toml" > "$src/tests/data/.budget_$$.toml"
trap 'kill -9 $(jobs -p) 2>/dev/null || true; rm -rf "$work" "$src/tests/data/.budget_$$.toml"' EXIT
must_refuse "$work/budget.log" "$aerobpm" calibrate "$src/tests/data/.budget_$$.toml" -o "$work/cal"
grep -q "max_evaluations" "$work/budget.log" && grep -q "at least 5" "$work/budget.log" \
  || { cat "$work/budget.log"; fail "the budget error does not name the key and the minimum"; }
echo "outputs: failed overwrite harmless, folder lock with takeover, output checked first, budget checked"
