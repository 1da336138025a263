#!/usr/bin/python3
"""Writes a LAMMPS data file of a bonded packing without aerobpm, to check `aerobpm import` against a file it did not
write (docs/validation.md): a jittered face-centred cubic lattice of equal spheres cut to a cylinder, a bond between
every pair of lattice neighbours, lengths in micrometres, atom style "hybrid bond sphere" (id type x y z molecule
diameter density), a Masses and a Velocities section, atom ids shuffled, bonds listed either way round, a box that
is periodic in x and narrower than the packing, so that the atoms beyond it are written wrapped with image flags.

Usage: scripts/lammps_test_packing.py OUT.data [--seed 1] [--radius-um 705.44] [--diameter-mm 12.2]
       [--length-mm 27.8] [--expected centres.csv]
Prints what the file holds (atoms, bonds, mean bond length, packing fraction of the cylinder, SHA-256) for the
comparison with the statistics `aerobpm import` prints."""
import argparse
import hashlib
import math

import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--radius-um", type=float, default=705.44)
    parser.add_argument("--diameter-mm", type=float, default=12.2)
    parser.add_argument("--length-mm", type=float, default=27.8)
    parser.add_argument("--density", type=float, default=147.0, help="kg/m^3, written as is")
    parser.add_argument("--expected", help="also write the unwrapped centres by ascending id (CSV id,x,y,z in um)")
    a = parser.parse_args()
    rng = np.random.default_rng(a.seed)
    r = a.radius_um
    big_r, length = 500.0 * a.diameter_mm, 1000.0 * a.length_mm
    # Nearest neighbours of the fcc lattice at 1.13 diameters; bonded below 1.2 diameters, jitter 1 % of r.
    spacing = 1.13 * 2.0 * r
    cube = spacing * math.sqrt(2.0)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * cube
    n_cells = int(math.ceil(2 * big_r / cube)) + 2, int(math.ceil(length / cube)) + 2
    points = []
    for i in range(-n_cells[0] // 2 - 1, n_cells[0] // 2 + 2):
        for j in range(-n_cells[0] // 2 - 1, n_cells[0] // 2 + 2):
            for k in range(0, n_cells[1] + 1):
                for b in basis:
                    p = np.array([i * cube, j * cube, k * cube]) + b
                    if math.hypot(p[0], p[1]) <= big_r - 1.02 * r and 1.02 * r <= p[2] <= length - 1.02 * r:
                        points.append(p)
    x = np.array(points) + rng.uniform(-0.01 * r, 0.01 * r, size=(len(points), 3))
    x = np.round(x, 6)  # micrometres with 6 decimals, as written
    n = len(x)
    # Bonds: pairs closer than 1.2 diameters (brute force over a sorted sweep in z).
    order = np.argsort(x[:, 2])
    bonds = []
    cut = 1.2 * 2.0 * r
    for a_idx in range(n):
        i = order[a_idx]
        for b_idx in range(a_idx + 1, n):
            j = order[b_idx]
            if x[j, 2] - x[i, 2] > cut:
                break
            if np.linalg.norm(x[i] - x[j]) < cut:
                bonds.append((i, j) if rng.random() < 0.5 else (j, i))
    lengths = [np.linalg.norm(x[i] - x[j]) for i, j in bonds]
    ids = rng.permutation(n) + 1  # atom i gets id ids[i]
    # A box periodic in x, 60 % of the packing's width: atoms beyond it written wrapped with image flags.
    half = 0.3 * 2 * big_r
    lx = 2 * half
    lines = ["LAMMPS data file of a jittered fcc packing in a cylinder (scripts/lammps_test_packing.py, not aerobpm)", "",
             f"{n} atoms", f"{len(bonds)} bonds", "1 atom types", "1 bond types", "6 extra bond per atom", "",
             f"{-half:.6f} {half:.6f} xlo xhi", f"{-big_r - 2 * r:.6f} {big_r + 2 * r:.6f} ylo yhi",
             f"{-2 * r:.6f} {length + 2 * r:.6f} zlo zhi", "", "Masses", "", "1 1.0", "",
             "Atoms # hybrid bond sphere", ""]
    wrapped = 0
    rows = []
    for i in rng.permutation(n):  # in no particular order
        xi, image = x[i, 0], 0
        while xi >= half:
            xi -= lx
            image += 1
        while xi < -half:
            xi += lx
            image -= 1
        wrapped += image != 0
        rows.append(f"{ids[i]} 1 {xi:.6f} {x[i, 1]:.6f} {x[i, 2]:.6f} 1 {2 * r:.6f} {a.density:g} {image} 0 0")
    lines += rows + ["", "Velocities", ""] + [f"{ids[i]} 0 0 0 0 0 0" for i in range(n)] + ["", "Bonds", ""]
    lines += [f"{q + 1} 1 {ids[i]} {ids[j]}" for q, (i, j) in enumerate(bonds)]
    text = "\n".join(lines) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    if a.expected:
        by_id = np.argsort(ids)
        with open(a.expected, "w") as f:
            f.write("id,x,y,z\n")
            for i in by_id:
                f.write(f"{ids[i]},{x[i, 0]:.6f},{x[i, 1]:.6f},{x[i, 2]:.6f}\n")
    fraction = n * 4.0 / 3.0 * math.pi * r ** 3 / (math.pi * big_r ** 2 * length)
    print(f"{a.out}: {n} atoms ({wrapped} written wrapped across x), {len(bonds)} bonds "
          f"({2 * len(bonds) / n:.3f} per atom), bond length mean {np.mean(lengths):.1f} um, min {np.min(lengths):.1f} "
          f"um, max {np.max(lengths):.1f} um, packing fraction {fraction:.4f} of the cylinder, "
          f"sha256 {hashlib.sha256(text.encode()).hexdigest()}")


if __name__ == "__main__":
    main()
