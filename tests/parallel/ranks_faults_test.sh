#!/usr/bin/env bash
# Faults of a job over MPI ranks: a work item that throws on one rank ends the job with one message naming the
# rank and the item, and what was written before stays; a rank killed outright ends the job (the launcher names
# the rank), the evaluation log keeps every row written, and the job resubmitted with another number of ranks
# resumes from it and ends bit for bit like an uninterrupted run; more ranks than items is fine.
#   ranks_faults_test.sh AEROBPM SOURCE_DIR [PARTS]
# PARTS: some of "item spare kill" (default: all).
set -euo pipefail
aerobpm=$1
data=$2/tests/data
parts=${3:-item spare kill}
wanted() { [[ " $parts " == *" $1 "* ]]; }
here=$(cd "$(dirname "$0")" && pwd)
source "$here/ranks_common.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# 1. A study whose 4th setting fails in its child, on rank 1 of 2.
if wanted item; then
if ranks_mpirun 2 "$aerobpm" study "$data/ranks_study_fault.toml" -o "$work/study" > "$work/study.log" 2>&1; then
  cat "$work/study.log"
  fail "the study with a refused setting succeeded"
fi
cat "$work/study.log"
message="rank 1 failed on item 'setting n400_v1e+06_s0.8_k1': study: setting n400_v1e+06_s0.8_k1 failed (exit code 1)"
[ "$(grep -cF "$message" "$work/study.log")" -eq 1 ] || fail "expected the message once: $message"
rows=$(grep -cv -e '^#' -e '^setting,' "$work/study/study.csv")
[ "$rows" -eq 2 ] || fail "study.csv should keep the 2 settings of the first round, has $rows"
echo "a failing item: rank and item named once, the finished round kept"
fi

# 2. More ranks than items: 4 ranks for the 3 specimens of a compression.
if wanted spare; then
ranks_mpirun 4 "$aerobpm" compress "$data/ranks_compress.toml" -o "$work/spare" > "$work/spare.log" 2>&1 ||
  { cat "$work/spare.log"; fail "4 ranks for 3 specimens"; }
echo "a spare rank idles and exits cleanly"
fi
wanted kill || exit 0

# 3. A calibration over 2 ranks whose rank 1 is killed, resumed over 3 ranks.
"$aerobpm" calibrate "$data/ranks_calibrate.toml" -o "$work/straight" > "$work/straight.log" 2>&1 ||
  { cat "$work/straight.log"; fail "the uninterrupted calibration"; }
logged() { local n; n=$(grep -c -e '^simplex' -e '^global' "$1/log.csv" 2>/dev/null) || true; echo "${n:-0}"; }
ranks_mpirun 2 "$aerobpm" calibrate "$data/ranks_calibrate.toml" -o "$work/killed" > "$work/killed.log" 2>&1 &
launcher=$!
while [ "$(logged "$work/killed")" -lt 5 ]; do
  kill -0 "$launcher" 2>/dev/null || { cat "$work/killed.log"; fail "the calibration ended before it could be killed"; }
  sleep 0.05
done
descendants() {
  local p
  for p in $(pgrep -P "$1"); do
    echo "$p"
    descendants "$p"
  done
}
rank1=""
for pid in $(descendants "$launcher"); do
  if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -x 'OMPI_COMM_WORLD_RANK=1' > /dev/null; then rank1=$pid; fi
done
[ -n "$rank1" ] || fail "no process of rank 1 under the launcher"
kill -9 "$rank1"
if wait "$launcher"; then fail "the job went on without rank 1"; fi
grep -q "rank 1" "$work/killed.log" || { cat "$work/killed.log"; fail "the launcher did not name rank 1"; }
# Every row written before the kill is a row of the uninterrupted run, in its order.
kept=$(wc -l < "$work/killed/log.csv")  # complete lines: a line torn by the kill is dropped when the log is read
diff <(head -n "$kept" "$work/killed/log.csv" | sed 's/,[^,]*$//') \
  <(head -n "$kept" "$work/straight/log.csv" | sed 's/,[^,]*$//') ||
  fail "the log of the killed job is not a prefix of the uninterrupted run's"
echo "rank 1 killed after $(logged "$work/killed") logged evaluations: job ended, rank named, log intact"

ranks_mpirun 3 "$aerobpm" calibrate "$data/ranks_calibrate.toml" -o "$work/killed" > "$work/resumed.log" 2>&1 ||
  { cat "$work/resumed.log"; fail "the resumed calibration"; }
grep -q "resuming from" "$work/resumed.log" || fail "the resubmitted job did not resume from the log"
same_calibration "$work/straight" "$work/killed" || fail "resumed over 3 ranks differs from the uninterrupted run"
echo "resumed over 3 ranks = uninterrupted run"
