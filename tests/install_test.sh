#!/usr/bin/env bash
# An installed tree is self-contained and relocatable: `cmake --install` into a prefix, the prefix moved elsewhere,
# and its bin/aerobpm still runs (its shared library found through its RPATH) and draws its plots with the
# scripts installed beside it (share/aerobpm/scripts), not those of the source tree; with the scripts removed it
# warns and names the path it looked in, and the run still succeeds.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
mv "$work/prefix" "$work/moved"
exe=$work/moved/bin/aerobpm
[ -x "$exe" ] || fail "no bin/aerobpm in the installed tree"
[ -f "$work/moved/share/aerobpm/scripts/plot_curves.py" ] || fail "no share/aerobpm/scripts/plot_curves.py"

sed "s|\.\./\.\./configs/|$src/configs/|" "$src/tests/data/compress_small.toml" > "$work/small.toml"
"$exe" --version > /dev/null || fail "the moved executable does not start"
"$exe" compress "$work/small.toml" -o "$work/run" > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "compress"; }
[ -s "$work/run/compression.png" ] || { cat "$work/run.log"; fail "no compression.png: the moved tree's scripts were not found"; }
grep -q "no plot" "$work/run.log" && { cat "$work/run.log"; fail "a plot was skipped"; }

rm -rf "$work/moved/share/aerobpm/scripts"
"$exe" compress "$work/small.toml" -o "$work/run2" > "$work/run2.log" 2>&1 || { cat "$work/run2.log"; fail "compress without scripts"; }
grep -q "no plot: $work/moved/share/aerobpm/scripts/plot_curves.py does not exist" "$work/run2.log" ||
  { cat "$work/run2.log"; fail "no warning naming the missing script"; }
[ -s "$work/run2/compression.csv" ] || fail "the run without scripts wrote no curve"
echo "installed, moved: runs, plots with its own scripts, warns without them"
