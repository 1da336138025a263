#!/usr/bin/python3
"""Plots a cost profile (aerobpm profile): relative cost against the relative step, one line per parameter.

Usage: plot_profile.py profile.csv profile.png   (run with /usr/bin/python3: Debian's matplotlib)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_save import save_figure


def main(src, out):
    rows = list(csv.DictReader(line for line in open(src) if not line.startswith("#")))
    fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=150)
    for name in dict.fromkeys(r["parameter"] for r in rows):
        pts = sorted((float(r["step"]), float(r["relative_cost"])) for r in rows if r["parameter"] == name)
        ax.plot([100 * p[0] for p in pts], [100 * p[1] for p in pts], "o-", ms=3, label=name)
    ax.set_xlabel("parameter change [%]")
    ax.set_ylabel("Eq. 3 cost / area under the measured curve [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
