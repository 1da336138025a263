#!/usr/bin/python3
"""Draws a calibration's posterior as a corner plot: each parameter's marginal (histogram of the samples) on the
diagonal, each pair's samples below it, the fitted point and the 90 % credible interval marked.

Usage: plot_posterior.py posterior.csv posterior.png   (run with /usr/bin/python3: Debian's matplotlib)
posterior.csv: '# fitted = v1,v2,...' and '# interval_<name> = lower,upper' lines, then one column per parameter.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from atomic_save import save_figure


def read(src):
    meta = {}
    with open(src) as f:
        lines = f.read().splitlines()
    for line in lines:
        if line.startswith("#") and "=" in line:
            key, value = line[1:].split("=", 1)
            meta[key.strip()] = [float(v) for v in value.split(",")]
    body = [line for line in lines if not line.startswith("#")]
    names = body[0].split(",")
    samples = np.array([[float(v) for v in line.split(",")] for line in body[1:] if line])
    return names, samples, meta


def main(src, out):
    names, samples, meta = read(src)
    d = len(names)
    fig, axes = plt.subplots(d, d, figsize=(2.3 * d, 2.3 * d), dpi=130, squeeze=False)
    fitted = meta.get("fitted")
    for i in range(d):
        for j in range(d):
            ax = axes[i][j]
            if j > i:
                ax.axis("off")
                continue
            if i == j:
                ax.hist(samples[:, i], bins=40, color="0.45")
                lo, hi = meta.get("interval_" + names[i], [np.nan, np.nan])
                ax.axvspan(lo, hi, color="C0", alpha=0.15, lw=0)
                if fitted:
                    ax.axvline(fitted[i], color="C3", lw=1)
                ax.set_yticks([])
            else:
                ax.plot(samples[:, j], samples[:, i], ".", ms=1.5, alpha=0.3, color="0.3")
                if fitted:
                    ax.plot(fitted[j], fitted[i], "+", color="C3", ms=8)
            if i == d - 1:
                ax.set_xlabel(names[j], fontsize=8)
            if j == 0 and i > 0:
                ax.set_ylabel(names[i], fontsize=8)
            ax.tick_params(labelsize=6)
    fig.suptitle("posterior: samples, 90 % credible intervals (blue), the fit (red)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
