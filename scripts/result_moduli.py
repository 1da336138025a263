#!/usr/bin/python3
"""Young's modulus of each specimen of aerobpm result files: the least-squares slope (with intercept) of the
loading branch between two strains, 1 % and 4 % by default, as calibrate/modulus.cpp computes it.

Usage: scripts/result_moduli.py RESULT.h5 [RESULT.h5 ...] [--from 0.01] [--to 0.04]
Prints one line per file: the moduli in MPa of specimens 0, 1, ... and their mean."""
import argparse

import h5py
import numpy as np


def modulus(strain, stress, lo, hi):
    keep = (strain >= lo) & (strain <= hi)
    if keep.sum() < 3:
        raise SystemExit(f"only {keep.sum()} loading points between strains {lo} and {hi} (need 3)")
    x, y = strain[keep], stress[keep]
    n = len(x)
    return (n * (x * y).sum() - x.sum() * y.sum()) / (n * (x * x).sum() - x.sum() ** 2)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+")
    parser.add_argument("--from", dest="lo", type=float, default=0.01)
    parser.add_argument("--to", dest="hi", type=float, default=0.04)
    args = parser.parse_args()
    for path in args.results:
        with h5py.File(path, "r") as f:
            moduli = []
            k = 0
            while f"curve/specimen_{k}/load/x" in f:
                g = f[f"curve/specimen_{k}/load"]
                moduli.append(modulus(np.asarray(g["x"]), np.asarray(g["y"]), args.lo, args.hi) * 1e-6)
                k += 1
        print(f"{path}: " + " ".join(f"{m:.5f}" for m in moduli) + f"  mean {np.mean(moduli):.5f} MPa")


if __name__ == "__main__":
    main()
