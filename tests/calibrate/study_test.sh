#!/usr/bin/env bash
# The fidelity study (aerobpm study): every setting gets a row with its wall time, memory and error; the
# reference's error is exactly zero and the others' are not; a second run of the same command runs nothing and
# writes the same table; --report on a study with a setting missing runs nothing and tables the finished ones.
#   study_test.sh AEROBPM CONFIG
set -euo pipefail
aerobpm=$1
config=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }
rows() { grep -v -e '^#' -e '^setting,' "$1"; }

"$aerobpm" study "$config" -o "$work/study" > "$work/first.log" 2>&1 || { cat "$work/first.log"; exit 1; }
csv=$work/study/study.csv
cat "$csv"
[ "$(rows "$csv" | wc -l)" -eq 4 ] || fail "expected 4 settings (reference, baseline, 400 particles, 16 m/s)"
# Columns: setting,particles,speed,safety,specimens,loading_only,wall,memory,error,error_load
rows "$csv" | awk -F, '
  NR == 1 { if ($9 != 0 || $10 != 0) { print "reference error not zero: " $9; exit 1 } next }
  { if (!($9 > 0.001 && $9 < 1.0)) { print $1 ": error " $9 " outside (0.1 %, 100 %)"; exit 1 }
    if (!($7 > 0 && $8 > 1)) { print $1 ": no wall time or memory"; exit 1 } }' || fail "table values"
[ -s "$work/study/study.md" ] || fail "no study.md"
cp "$csv" "$work/after_first.csv"

"$aerobpm" study "$config" -o "$work/study" > "$work/second.log" 2>&1 || { cat "$work/second.log"; exit 1; }
if grep -q "running" "$work/second.log"; then fail "the second run ran settings again"; fi
[ "$(grep -c 'done earlier' "$work/second.log")" -eq 4 ] || fail "the second run did not find the 4 settings"
diff "$work/after_first.csv" "$csv" || fail "the second run wrote another table"

# Drop the 16 m/s setting: --report runs nothing and tables the three finished settings.
grep -v '_v16000_' "$work/after_first.csv" > "$csv"
"$aerobpm" study "$config" -o "$work/study" --report > "$work/report.log" 2>&1 || { cat "$work/report.log"; exit 1; }
grep -q "n500_v16000_s0.8_k1 not run yet" "$work/report.log" || fail "--report did not name the missing setting"
if grep -q "running" "$work/report.log"; then fail "--report ran a setting"; fi
[ "$(rows "$csv" | wc -l)" -eq 3 ] || fail "--report should table 3 finished settings"
diff <(rows "$work/after_first.csv" | grep -v '_v16000_') <(rows "$csv") || fail "--report changed rows"
echo "study: complete table, resumed without rerunning, partial report"
