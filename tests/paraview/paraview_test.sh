#!/usr/bin/env bash
# ParaView opens what aerobpm writes: the XDMF files of a specimen (generate, cg_300), of the same specimen moved
# to another folder with its .h5, and of the final states of a two-specimen compression (seeds 1 and 2, 5 %
# strain), each read by ParaView's "Xdmf3 Reader" (Xdmf3ReaderT) under pvpython and checked by open_outputs.py
# against the HDF5 file: the grids, point and cell counts, cell sizes, bounds, and one field's range to 1e-12.
# The expectations are read with /usr/bin/python3 + h5py, so pvpython needs no h5py. Needs python3-paraview (no X
# server: nothing is rendered); labelled slow, so the default suite never needs ParaView.
#   paraview_test.sh AEROBPM SOURCE_DIR
set -euo pipefail
aerobpm=$1
src=$2
check=$src/tests/paraview/open_outputs.py
fail() { echo "FAILED: $*"; exit 1; }
pvpython=$(command -v pvpython || true)
[ -n "$pvpython" ] ||
  fail "pvpython not found; install ParaView's Python: apt-get install --no-install-recommends python3-paraview"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Checks one XDMF file; a reader that aborts (a dataset it cannot open) is reported with its own message.
open_xdmf() {
  local xdmf=$1 log=$work/$(basename "$1").log rc=0
  echo "${xdmf#"$work"/}:"
  /usr/bin/python3 "$check" "$xdmf" --write-expected "$work/expected.json"
  "$pvpython" "$check" "$xdmf" --expected "$work/expected.json" > "$log" 2>&1 || rc=$?
  if [ "$rc" -ne 0 ]; then
    grep -E "^MISMATCH|what\(\)|ERR\||unable to open file: name|doesn.t exist" "$log" || tail -20 "$log"
    if [ "$rc" -eq 1 ]; then fail "$xdmf does not match its HDF5 file"; fi
    fail "pvpython exited with $rc reading $xdmf (the reader aborted; log above)"
  fi
  grep "^ok:" "$log"
}

# 1. A specimen, then the same pair moved: the .xdmf names its .h5 relative to itself.
"$aerobpm" generate "$src/configs/specimens/cg_300.toml" -o "$work/specimen.h5" > "$work/generate.txt" 2>&1 ||
  { cat "$work/generate.txt"; fail "aerobpm generate"; }
open_xdmf "$work/specimen.xdmf"
mkdir "$work/moved"
mv "$work/specimen.h5" "$work/specimen.xdmf" "$work/moved/"
open_xdmf "$work/moved/specimen.xdmf"

# 2. The final states of a compression of two specimens.
cat > "$work/compress.toml" <<EOF
[specimen]
config = "$src/configs/specimens/cg_300.toml"
seeds = [1, 2]

[compression]
max_strain = 0.05
punch_speed_mm_s = 8000.0
EOF
"$aerobpm" compress "$work/compress.toml" -o "$work/run" > "$work/compress.txt" 2>&1 ||
  { cat "$work/compress.txt"; fail "aerobpm compress"; }
open_xdmf "$work/run/compression.xdmf"
version=$("$pvpython" -c 'from paraview.simple import *; print(GetParaViewSourceVersion())' 2>/dev/null)
echo "ok: $version reads the specimen and final-state XDMF files"
