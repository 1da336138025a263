#!/usr/bin/python3
"""Plots load/unload (or force-displacement) curves from aerobpm CSV files into one PNG.

Usage: plot_curves.py OUT.png LABEL=FILE.csv [LABEL=FILE.csv ...] [--title T] [--xlabel X] [--ylabel Y]
A label starting with "measured" is drawn as points with its standard deviation band; one starting with "band" as
the shaded range of a prediction band with its median; others as lines.
CSV columns: strain (or displacement_mm), stress_MPa (or force_N), stress_std_MPa (or force_std_N), branch; a band:
strain, p05_MPa, p50_MPa, p95_MPa, branch.
Run with /usr/bin/python3 (Debian's matplotlib).
"""
import csv
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_save import save_figure


def read(path):
    rows = [r for r in csv.reader(line for line in open(path) if not line.startswith("#"))]
    header, body = rows[0], rows[1:]
    data = {}
    for r in body:
        if not r:
            continue
        data.setdefault(r[-1], []).append([float(v) for v in r[:-1]])
    return header, data


def main(argv):
    opts = {"--title": "", "--xlabel": None, "--ylabel": None}
    args, k = [], 1
    while k < len(argv):
        if argv[k] in opts:
            opts[argv[k]] = argv[k + 1]
            k += 2
        else:
            args.append(argv[k])
            k += 1
    out, series = args[0], args[1:]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=150)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    header = None
    for n, item in enumerate(series):
        label, path = item.split("=", 1)
        header, data = read(path)
        # A band takes the colour of the prediction before it.
        c = colors[(n - 1 if label.startswith("band") and n > 0 else n) % len(colors)]
        for branch, pts in data.items():
            x = [p[0] * (100.0 if header[0] == "strain" else 1.0) for p in pts]
            y = [p[1] for p in pts]
            s = [p[2] for p in pts]
            name = f"{label} ({branch})" if len(data) > 1 else label
            style = "--" if branch == "unload" else "-"
            if label.startswith("band"):
                ax.fill_between(x, [p[1] for p in pts], [p[3] for p in pts], color=c, alpha=0.2, lw=0,
                                label=f"{label}: 5-95 %" if branch == "load" else None)
                ax.plot(x, [p[2] for p in pts], ":", lw=1.0, color=c)
            elif label.startswith("measured"):
                ax.fill_between(x, [a - b for a, b in zip(y, s)], [a + b for a, b in zip(y, s)], color=c, alpha=0.15)
                ax.plot(x, y, "o", ms=2.0, color=c, label=name)
            else:
                if any(v > 0 for v in s):
                    ax.fill_between(x, [a - b for a, b in zip(y, s)], [a + b for a, b in zip(y, s)], color=c,
                                    alpha=0.12)
                ax.plot(x, y, style, lw=1.4, color=c, label=name)
    strain_axis = header is not None and header[0] == "strain"
    ax.set_xlabel(opts["--xlabel"] or ("strain [%]" if strain_axis else header[0]))
    ax.set_ylabel(opts["--ylabel"] or ("stress [MPa]" if strain_axis else header[1]))
    # Wrapped to the figure's width: a calibration's title names every parameter and its verdict.
    lines = [w for line in opts["--title"].split("\n") for w in textwrap.wrap(line, width=84)]
    ax.set_title("\n".join(lines), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out)


if __name__ == "__main__":
    main(sys.argv)
