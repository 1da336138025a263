"""Opens an aerobpm XDMF file with ParaView's "Xdmf3 Reader" (Xdmf3ReaderT) and checks it against its HDF5 file.

Usage (ParaView's Python, headless):
  xvfb-run -a pvpython --force-offscreen-rendering open_outputs.py FILE.xdmf [--expected EXPECTED.json]
  /usr/bin/python3 open_outputs.py FILE.xdmf --write-expected EXPECTED.json    (h5py only, no ParaView)

The expected numbers come from the .h5 beside the .xdmf (same stem), read with h5py: per grid the point count
(rows of the positions), the cell count (one vertex cell per particle, one line per bond), the cell type and size
(poly-vertex of 1 point, poly-line of 2 points), the bounds of the positions and the range (min, max) of one
field (particles: radius; bonds: length0 for a specimen, residual strain for a result). A specimen
(format "aerobpm-specimen") has the grids "particles" and "bonds"; a result ("aerobpm-result") has
"/final_state/specimen_K particles" and "... bonds" for each K. Under pvpython h5py may not be importable: then
write the expectations with /usr/bin/python3 (--write-expected) and pass them with --expected.
Ranges and bounds must agree to 1e-12 relative. Exits 1 with one line per mismatch.
"""
import argparse
import json
import os
import sys

RELATIVE = 1e-12


def expectations(xdmf_path):
    """The grids the XDMF file should give, from the HDF5 file beside it."""
    import h5py
    import numpy as np

    h5_path = os.path.splitext(xdmf_path)[0] + ".h5"
    grids = []

    def grid(name, position, cells, cell_points, array, centre, values):
        x = np.asarray(position)
        v = np.asarray(values, dtype=float)
        return {"name": name, "points": int(x.shape[0]), "cells": int(cells), "cell_points": cell_points,
                "bounds": [float(b) for axis in range(3) for b in (x[:, axis].min(), x[:, axis].max())],
                "array": array, "centre": centre, "range": [float(v.min()), float(v.max())] if v.size else None}

    with h5py.File(h5_path, "r") as f:
        kind = f.attrs.get("format")
        kind = kind.decode() if isinstance(kind, bytes) else kind
        if kind == "aerobpm-specimen":
            x = f["particles/position"][()]
            grids.append(grid("particles", x, len(x), 1, "radius", "point", f["particles/radius"][()]))
            grids.append(grid("bonds", x, len(f["bonds/particles"]), 2, "length0", "cell", f["bonds/length0"][()]))
        elif kind == "aerobpm-result":
            k = 0
            while f"final_state/specimen_{k}/position" in f:
                g = f"/final_state/specimen_{k}"
                x = f[g + "/position"][()]
                grids.append(grid(g + " particles", x, len(x), 1, "radius", "point", f[g + "/radius"][()]))
                grids.append(grid(g + " bonds", x, len(f[g + "/bond_particles"]), 2, "residual strain", "cell",
                                  f[g + "/bond_strain"][()]))
                k += 1
        else:
            sys.exit(f"{h5_path}: attribute format is {kind!r}, not aerobpm-specimen or aerobpm-result")
    if not grids:
        sys.exit(f"{h5_path}: no grids expected (a result without /final_state/specimen_0)")
    return {"h5": h5_path, "kind": kind, "grids": grids}


def close(a, b):
    return abs(a - b) <= RELATIVE * max(abs(a), abs(b)) or a == b


def read_blocks(xdmf_path):
    """(name, dataset) of every leaf block as Xdmf3ReaderT gives them."""
    from paraview import servermanager
    from paraview.simple import Xdmf3ReaderT

    # An absolute path: given a bare name ("s.xdmf") the Xdmf3 readers of ParaView 5.11 look for the HDF5 file
    # at "s.xdmfs.h5" and abort; "./s.xdmf" and absolute paths work.
    reader = Xdmf3ReaderT(FileName=[os.path.abspath(xdmf_path)])
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    blocks = []
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            meta = it.GetCurrentMetaData()
            name = meta.Get(data.NAME()) if meta.Has(data.NAME()) else None
            blocks.append((name, it.GetCurrentDataObject()))
            it.GoToNextItem()
    else:
        blocks.append((None, data))
    return blocks


def check(xdmf_path, expected):
    errors = []
    blocks = read_blocks(xdmf_path)
    names = [n for n, _ in blocks]
    wanted = [g["name"] for g in expected["grids"]]
    if names != wanted:
        errors.append(f"grids: expected {wanted}, the reader gave {names}")
    by_name = dict(blocks)
    for g in expected["grids"]:
        where = f"{xdmf_path}: grid {g['name']!r}"
        b = by_name.get(g["name"])
        if b is None:
            continue  # already reported
        if b.GetNumberOfPoints() != g["points"]:
            errors.append(f"{where}: {b.GetNumberOfPoints()} points, expected {g['points']} (rows of the positions)")
        if b.GetNumberOfCells() != g["cells"]:
            errors.append(f"{where}: {b.GetNumberOfCells()} cells, expected {g['cells']}")
        sizes = {b.GetCell(c).GetNumberOfPoints() for c in range(b.GetNumberOfCells())}
        if b.GetNumberOfCells() and sizes != {g["cell_points"]}:
            errors.append(f"{where}: cells of {sorted(sizes)} points, expected {g['cell_points']}")
        if b.GetNumberOfPoints():
            bounds = b.GetBounds()
            if not all(close(a, e) for a, e in zip(bounds, g["bounds"])):
                errors.append(f"{where}: bounds {list(bounds)}, the HDF5 positions span {g['bounds']}")
        fields = b.GetPointData() if g["centre"] == "point" else b.GetCellData()
        array = fields.GetArray(g["array"])
        if array is None:
            present = [fields.GetArrayName(i) for i in range(fields.GetNumberOfArrays())]
            errors.append(f"{where}: no {g['centre']} array {g['array']!r} (it has {present})")
        elif g["range"] is not None:
            found = array.GetRange(0)
            if not (close(found[0], g["range"][0]) and close(found[1], g["range"][1])):
                errors.append(f"{where}: {g['array']} range {list(found)}, the HDF5 dataset's is {g['range']}")
    return blocks, errors


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("xdmf")
    parser.add_argument("--expected", help="JSON written by --write-expected (otherwise read the .h5 with h5py)")
    parser.add_argument("--write-expected", metavar="JSON", help="only write the expectations (needs h5py only)")
    args = parser.parse_args()
    if not os.path.isfile(args.xdmf):
        sys.exit(f"{args.xdmf}: no such file")
    if args.write_expected:
        with open(args.write_expected, "w") as out:
            json.dump(expectations(args.xdmf), out, indent=1)
        return 0
    if args.expected:
        with open(args.expected) as f:
            expected = json.load(f)
    else:
        try:
            expected = expectations(args.xdmf)
        except ImportError:
            sys.exit("h5py cannot be imported here: write the expectations with /usr/bin/python3 "
                     f"{sys.argv[0]} {args.xdmf} --write-expected E.json, then pass --expected E.json")
    blocks, errors = check(args.xdmf, expected)
    if errors:
        for e in errors:
            print("MISMATCH:", e)
        return 1
    for g in expected["grids"]:
        r = g["range"]
        shown = f"[{r[0]:.17g}, {r[1]:.17g}]" if r else "(no values)"
        print(f"ok: {os.path.basename(args.xdmf)} grid {g['name']!r}: {g['points']} points, {g['cells']} cells, "
              f"{g['array']} in {shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
