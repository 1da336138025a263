#!/usr/bin/env bash
# Outputs are never lost or half-written, and one run owns its output folder:
#  1. an overwrite that fails (file size limit, as on a full disk) leaves the previous specimen intact, removes
#     its temporary file and names the path and the system's reason; no crash at exit;
#  2. a second run into a folder in use refuses at once and names the holder; after the holder is killed
#     (kill -9), its stale lock is taken over;
#  3. an output that is a file is refused before any specimen is made;
#  4. a calibration budget no larger than the first simplex is refused with the key's name;
#  5. a run's files are one set: a compression that fails while writing (size limit) leaves every file of the
#     previous compression as it was, and an export of a CSV pair that fails leaves the old pair, not a new
#     particles file beside an old bonds file;
#  6. an output that is a symbolic link is written through to its target;
#  7. a study sent SIGTERM ends its child compress and exits with 143 (temporaries removed: tests/io);
#  8. a second generate into the file a first one is writing refuses and names it.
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
# 5. Sets of files: a failed compression into the folder of a finished one, a failed export over a CSV pair.
"$aerobpm" compress "$src/tests/data/compress_small.toml" -o "$work/set" > "$work/c1.log" 2>&1 \
  || { cat "$work/c1.log"; fail "the first compression failed"; }
mkdir "$work/set_before"
cp "$work"/set/compression.* "$work/set_before/"
rc=0
(trap '' XFSZ; ulimit -f 16; "$aerobpm" compress "$src/tests/data/compress_small.toml" --speed 7000 -o "$work/set") \
  > "$work/c2.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { cat "$work/c2.log"; fail "a compression that cannot write its files should exit with 1, got $rc"; }
grep -q "compression.h5: cannot write: File too large" "$work/c2.log" || { cat "$work/c2.log"; fail "no message naming the file"; }
for f in "$work"/set_before/*; do
  cmp -s "$f" "$work/set/$(basename "$f")" || fail "$(basename "$f") of the previous compression was replaced"
done
[ -z "$(ls "$work/set" | grep tmp)" ] || fail "a temporary file was left: $(ls "$work/set")"
"$aerobpm" export "$work/s.h5" --csv "$work/p.csv" "$work/b.csv" > /dev/null 2>&1 || fail "the first export failed"
cp "$work/p.csv" "$work/p_before.csv"; cp "$work/b.csv" "$work/b_before.csv"
rc=0
(trap '' XFSZ; ulimit -f 40; "$aerobpm" export "$work/set/compression.h5" --csv "$work/p.csv" "$work/b.csv") \
  > "$work/e2.log" 2>&1 || rc=$?
[ "$rc" -eq 1 ] || { cat "$work/e2.log"; fail "an export that cannot write should exit with 1, got $rc"; }
grep -q "b.csv: cannot write: File too large" "$work/e2.log" || { cat "$work/e2.log"; fail "no message naming b.csv"; }
cmp -s "$work/p.csv" "$work/p_before.csv" || fail "p.csv was replaced though b.csv could not be"
cmp -s "$work/b.csv" "$work/b_before.csv" || fail "b.csv was changed"

# 6. An output that is a symbolic link is written through to its target; the link stays a link.
echo old > "$work/target.csv"
ln -s target.csv "$work/link.csv"
"$aerobpm" export "$work/s.h5" --csv "$work/link.csv" "$work/b3.csv" > /dev/null 2>&1 || fail "the export through a link failed"
[ -L "$work/link.csv" ] || fail "the symbolic link was replaced by a file"
grep -q "^id,x,y,z,radius" "$work/target.csv" || fail "the link's target was not written"

# 7. SIGTERM: a study ends its running child (an aerobpm compress) and exits with 128 + 15.
"$aerobpm" study "$src/tests/data/study_small.toml" -o "$work/study" > "$work/study.log" 2>&1 &
study=$!
child=
for _ in $(seq 300); do child=$(pgrep -P "$study" -f "aerobpm compress" || true); [ -n "$child" ] && break; sleep 0.1; done
[ -n "$child" ] || { cat "$work/study.log"; fail "the study started no compress"; }
kill -TERM "$study"
rc=0; wait "$study" || rc=$?
[ "$rc" -eq 143 ] || fail "a study sent SIGTERM should exit with 143, got $rc"
for _ in $(seq 50); do kill -0 "$child" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$child" 2>/dev/null; then fail "the study's child compress (pid $child) is still running"; fi

# 8. Two runs into one output file: the second refuses at once and names the first; SIGTERM ends the first with
#    143 and leaves no temporary.
"$aerobpm" generate "$src/configs/specimens/cg_5k.toml" -o "$work/big.h5" > "$work/big.log" 2>&1 &
big=$!
for _ in $(seq 100); do [ -s "$work/.big.h5.lock" ] && break; sleep 0.1; done
must_refuse "$work/second_generate.log" "$aerobpm" generate "$src/configs/specimens/cg_300.toml" -o "$work/big.h5"
grep -q "big.h5: the output file is in use by aerobpm generate .*cg_5k.toml (pid $big" "$work/second_generate.log" \
  || { cat "$work/second_generate.log"; fail "the second generate does not name the first"; }
kill -TERM "$big"
rc=0; wait "$big" || rc=$?
[ "$rc" -eq 143 ] || fail "a generate sent SIGTERM should exit with 143, got $rc"
[ -z "$(ls -A "$work" | grep 'big.*tmp')" ] || fail "a temporary was left: $(ls -A "$work")"

echo "outputs: failed overwrite harmless, folder lock with takeover, output checked first, budget checked, sets replaced whole, links written through, SIGTERM forwarded, one run per file"
