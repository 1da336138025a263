#!/usr/bin/env bash
# `aerobpm import` of a LAMMPS data file that aerobpm did not write (scripts/lammps_test_packing.py: hybrid bond
# sphere, micrometres, shuffled ids, bonds either way round, atoms wrapped across a periodic x with image flags):
# the counts, every centre (unwrapped, in id order) to 1e-12 of the packing's size, the radius, the bond lengths
# and the SHA-256 of the provenance. Usage: lammps_import_test.sh AEROBPM SOURCE_DIR
set -euo pipefail
aerobpm=$1 root=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
/usr/bin/python3 "$root/scripts/lammps_test_packing.py" "$dir/fcc.data" --expected "$dir/centres.csv" > "$dir/script.txt"
"$aerobpm" import "$root/configs/specimens/cg_1k.toml" --lammps "$dir/fcc.data" --length-unit 1e-6 \
  --atom-style "hybrid bond sphere" -o "$dir/fcc.h5" > "$dir/import.txt"
/usr/bin/python3 - "$dir" <<'PY'
import hashlib, re, sys
import h5py, numpy as np
d = sys.argv[1]
said = open(f"{d}/script.txt").read()
atoms, bonds = (int(v) for v in re.search(r"(\d+) atoms .* (\d+) bonds", said).groups())
expected = np.loadtxt(f"{d}/centres.csv", delimiter=",", skiprows=1)
with h5py.File(f"{d}/fcc.h5", "r") as f:
    x = np.asarray(f["particles/position"])
    r = np.asarray(f["particles/radius"])
    ends = np.asarray(f["bonds/particles"])
    l0 = np.asarray(f["bonds/length0"])
    sha = f["provenance"].attrs["source_0_sha256"]
    sha = sha.decode() if isinstance(sha, bytes) else sha
    assert f["stats"].attrs["particles"] == atoms and f["stats"].attrs["bonds"] == bonds, "counts"
assert len(x) == atoms and len(ends) == bonds, (len(x), len(ends))
error = np.abs(x - expected[:, 1:] * 1e-6).max() / 0.0278
assert error < 1e-12, f"centres differ by {error} of the length"
assert np.all(r == 0.5 * 1410.88 * 1e-6), "radius"
assert np.all(ends[:, 0] < ends[:, 1]), "bond ends"
length = np.linalg.norm(x[ends[:, 0]] - x[ends[:, 1]], axis=1)
assert np.abs(l0 - length).max() < 1e-15, "L0"
assert sha == hashlib.sha256(open(f"{d}/fcc.data", "rb").read()).hexdigest(), "sha256"
print(f"ok: {atoms} atoms, {bonds} bonds, centres within {error:.2g} of the length")
PY
