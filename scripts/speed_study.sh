#!/usr/bin/env bash
# Punch-speed convergence study (docs/compression.md): runs the compression of CONFIG at each speed (mm/s, from
# fast to slow) and prints the Eq. 3 distance between each speed v and v/2, relative to the area under the slower
# curve. The default punch speed is the fastest v whose distance to v/2 is below 1 %.
#   scripts/speed_study.sh configs/compression/alginate_5gL_cg1k.toml 8000 4000 2000 1000 500
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
aerobpm="$root/build/app/aerobpm"
config=$1
shift
out=${AEROBPM_RESULTS:-results}/speed_study/$(basename "$config" .toml)
mkdir -p "$out"
prev=""
for v in "$@"; do
  "$aerobpm" compress "$config" --speed "$v" -o "$out/v$v" > "$out/v$v.log" 2>&1
  summary=$(grep -E "specimen\(s\) in" "$out/v$v.log" | sed 's/.*\] //')
  echo "v = $v mm/s: $summary"
  if [ -n "$prev" ]; then
    echo "  distance between v = $prev and v = $v mm/s: $("$aerobpm" distance "$out/v$v/compression.csv" "$out/v$prev/compression.csv")"
  fi
  prev=$v
done
