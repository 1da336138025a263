#!/usr/bin/python3
"""Plots the cost of every simplex evaluation of a calibration, and the best so far.

Usage: plot_history.py history.csv cost.png   (run with /usr/bin/python3: Debian's matplotlib)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_save import save_figure


def main(src, out):
    rows = [r for r in csv.DictReader(line for line in open(src) if not line.startswith("#"))]
    rows = [r for r in rows if r["stage"] == "simplex"]
    n = list(range(1, len(rows) + 1))
    cost = [float(r["cost_MPa"]) for r in rows]
    best = [float(r["best_cost_MPa"]) for r in rows]
    fig, ax = plt.subplots(figsize=(6.0, 3.8), dpi=150)
    ax.semilogy(n, cost, ".", ms=4, label="evaluation")
    ax.semilogy(n, best, "-", lw=1.5, label="best so far")
    ax.set_xlabel("simplex evaluation")
    ax.set_ylabel("Eq. 3 cost [MPa]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
