#!/usr/bin/env bash
# A calibration killed (SIGKILL) in the middle and restarted with the same command resumes from its log without
# re-running finished evaluations, and ends exactly like an uninterrupted run.
#   resume_test.sh AEROBPM CONFIG
set -euo pipefail
aerobpm=$1
config=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
simplex_lines() {
  local n
  n=$(grep -c '^simplex' "$1/log.csv" 2>/dev/null) || true
  echo "${n:-0}"
}

"$aerobpm" calibrate "$config" -o "$work/straight" > "$work/straight.log" 2>&1 || { cat "$work/straight.log"; exit 1; }

"$aerobpm" calibrate "$config" -o "$work/killed" > "$work/first.log" 2>&1 &
pid=$!
while [ "$(simplex_lines "$work/killed")" -lt 10 ]; do
  kill -0 "$pid" 2>/dev/null || { echo "the first run ended before it could be killed"; exit 1; }
  sleep 0.05
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
done_before=$(simplex_lines "$work/killed")
echo "killed after $done_before finished simplex evaluations"

"$aerobpm" calibrate "$config" -o "$work/killed" > "$work/second.log" 2>&1
replayed=$(grep -c 'from the log' "$work/second.log") || true
echo "the restarted run replayed $replayed evaluations from the log"
[ "$replayed" -ge "$done_before" ] || { echo "expected at least $done_before replayed evaluations"; exit 1; }
grep -q "resuming from" "$work/second.log"

# Same result, same sequence of evaluations.
diff "$work/straight/fitted.toml" "$work/killed/fitted.toml"
drop_time() { sed 's/,[^,]*$//' "$1"; }  # the last column is the wall time
diff <(drop_time "$work/straight/log.csv") <(drop_time "$work/killed/log.csv")
echo "resumed calibration = uninterrupted calibration"
