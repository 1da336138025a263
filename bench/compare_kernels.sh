#!/usr/bin/env bash
# Before/after throughput of the kernel in one run: builds bench_kernel of a base revision and of the current
# tree, then runs the two binaries alternately, so that both see the same machine state (the machine is noisy).
#
#   bench/compare_kernels.sh [-b BASE_REV] [-r ROUNDS] [-t MIN_TIME_S] [-f FILTER]
#
#   -b  base revision (default: git merge-base HEAD main)
#   -r  rounds; each round runs both binaries once, in alternating order (default 3)
#   -t  --benchmark_min_time per case, seconds (default 2)
#   -f  --benchmark_filter (default: every case of bench_kernel: 1k particles on 1 thread, 20k on 1 and 2 threads
#       squeezed by 2 % and by 20 %, 100k on 1 and 2 threads squeezed by 2 %; the 100k cases take minutes to set up)
#
# The base is built from a temporary git worktree with the CURRENT bench/bench_kernel.cpp and bench_scene.hpp copied in, so both
# binaries run the same cases with the same harness and differ only in the kernel. The current tree (with
# uncommitted changes) is built in build/ (configured Release if it is not yet). Builds use -j1.
# Prints the median bond-steps/s and interaction-steps/s (bonds and touching contacts) of the rounds per case and
# the after/before ratios.
set -euo pipefail

root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
base=""
rounds=3
min_time=2
filter='Step/'
while getopts "b:r:t:f:h" opt; do
  case $opt in
    b) base=$OPTARG ;;
    r) rounds=$OPTARG ;;
    t) min_time=$OPTARG ;;
    f) filter=$OPTARG ;;
    *) sed -n '2,14p' "$0"; exit 2 ;;
  esac
done
[[ -n $base ]] || base=$(git -C "$root" merge-base HEAD main)
base=$(git -C "$root" rev-parse --verify "$base^{commit}")

work=$(mktemp -d "${TMPDIR:-/tmp}/compare_kernels.XXXXXX")
cleanup() {
  git -C "$root" worktree remove --force "$work/src" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

build_bench() {  # source dir, build dir
  if [[ ! -f $2/CMakeCache.txt ]]; then
    cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DAEROBPM_TESTS=OFF >"$work/cmake.log" 2>&1 ||
      { cat "$work/cmake.log"; exit 1; }
  fi
  make -C "$2" -j1 bench_kernel >"$work/make.log" 2>&1 || { tail -50 "$work/make.log"; exit 1; }
}

echo "base    $(git -C "$root" log -1 --format='%h %s' "$base" | cut -c1-90)"
echo "current $(git -C "$root" log -1 --format='%h %s' HEAD | cut -c1-90)$(git -C "$root" diff --quiet HEAD || echo ' + uncommitted changes')"
echo "building base in $work ..."
git -C "$root" worktree add --detach "$work/src" "$base" >/dev/null 2>&1
cp "$root/bench/bench_kernel.cpp" "$root/bench/bench_scene.hpp" "$work/src/bench/"
build_bench "$work/src" "$work/build"
echo "building current tree in $root/build ..."
build_bench "$root" "$root/build"

declare -A bin=([before]="$work/build/bench/bench_kernel" [after]="$root/build/bench/bench_kernel")
for ((r = 1; r <= rounds; ++r)); do
  order=(before after)
  ((r % 2)) || order=(after before)  # alternate who goes first, so a drift in machine load cancels
  for which in "${order[@]}"; do
    "${bin[$which]}" --benchmark_filter="$filter" --benchmark_min_time="$min_time" \
      --benchmark_out_format=json --benchmark_out="$work/$which.$r.json" >/dev/null 2>&1
    python3 - "$work/$which.$r.json" "round $r/$rounds $which:" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
print(sys.argv[2], " ".join(f"{b['name'][8:-10]}={b['interaction_steps_per_s'] / 1e6:.2f}M" for b in runs))
EOF
  done
done

python3 - "$work" "$rounds" <<'EOF'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
rates = {}  # (counter, case) -> which -> [rate per round]
counters = ("bond_steps_per_s", "interaction_steps_per_s")
for which in ("before", "after"):
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{work}/{which}.{r}.json"))["benchmarks"]:
            case = b["name"].removeprefix("BM_Step/").removesuffix("/real_time")
            for c in counters:
                rates.setdefault((c, case), {}).setdefault(which, []).append(b[c])
for c in counters:
    print(f"\nmedian of {rounds} rounds, {c.removesuffix('_per_s').replace('_', '-')}/s (min..max in brackets)")
    print(f"{'case':<46} {'before':>24} {'after':>24} {'after/before':>13}")
    for (counter, case), by in rates.items():
        if counter != c:
            continue
        cell = lambda v: f"{statistics.median(v)/1e6:6.2f}M [{min(v)/1e6:.2f}..{max(v)/1e6:.2f}]"
        ratio = statistics.median(by["after"]) / statistics.median(by["before"])
        print(f"{case:<46} {cell(by['before']):>24} {cell(by['after']):>24} {ratio:>12.3f}x")
EOF
