#!/usr/bin/python3
"""Table and Pareto plot of a fidelity study (aerobpm study): error against wall time.

Usage: plot_study.py study.csv OUTPUT_DIR   -> OUTPUT_DIR/study.md, OUTPUT_DIR/pareto.png
(run with /usr/bin/python3: Debian's matplotlib)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from atomic_save import save_figure, save_text


def pareto(points):
    """Indices of the points no other point beats in both wall time and error."""
    front, best = [], float("inf")
    for i in sorted(range(len(points)), key=lambda k: (points[k][0], points[k][1])):
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def main(src, out):
    with open(src) as f:
        first = f.readline()
    baseline_name = first.split("baseline")[-1].strip() if "baseline" in first else None
    rows = list(csv.DictReader(line for line in open(src) if not line.startswith("#")))
    ref = rows[0]
    others = rows[1:]
    # Each setting differs from the baseline in one factor: that factor names its group in the plot.
    base = next((r for r in rows if r["setting"] == baseline_name), ref)
    pts = [(float(r["wall_seconds"]), max(float(r["relative_error"]), 1e-6)) for r in others]
    front = set(pareto(pts))
    lines = [
        f"Reference (highest fidelity): `{ref['setting']}` ({float(ref['wall_seconds']):.0f} s, "
        f"{float(ref['peak_memory_MB']):.0f} MB).",
        "",
        "| setting | particles | speed (mm/s) | dt safety | specimens | wall time (s) | peak memory (MB) | "
        "error (% of area) | loading-branch error (%) | Pareto |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for i, r in enumerate(others):
        lines.append(
            f"| `{r['setting']}` | {r['particles']} | {float(r['speed_mm_s']):g} | {float(r['time_step_safety']):g} | "
            f"{r['specimens']}{' (loading only)' if r['loading_only'] == '1' else ''} | {float(r['wall_seconds']):.1f} | "
            f"{float(r['peak_memory_MB']):.0f} | {100 * float(r['relative_error']):.2f} | "
            f"{100 * float(r['relative_error_load']):.2f} | {'yes' if i in front else ''} |")
    save_text(os.path.join(out, "study.md"), "\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=150)
    groups = {}
    for i, r in enumerate(others):
        groups.setdefault(kind(r, base), []).append(i)
    for name, idx in groups.items():
        ax.loglog([pts[i][0] for i in idx], [100 * pts[i][1] for i in idx], "o", ms=5, label=name)
        for i in idx:
            ax.annotate(label(others[i], base), (pts[i][0], 100 * pts[i][1]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    f = sorted(front, key=lambda i: pts[i][0])
    ax.loglog([pts[i][0] for i in f], [100 * pts[i][1] for i in f], "k--", lw=1, label="Pareto front")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("Eq. 3 distance to the reference [% of its area]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, os.path.join(out, "pareto.png"))


FACTORS = (("particles", "particles"), ("speed_mm_s", "punch speed"), ("time_step_safety", "dt safety"),
           ("specimens", "specimens"))


def changed(r, base):
    """The factors in which a setting differs from the baseline."""
    return [name for key, name in FACTORS if r[key] != base[key]]


def kind(r, base):
    """The plot group of a setting: the factors it changes (loading-only settings apart)."""
    if r["setting"] == base["setting"]:
        return "baseline"
    if r["loading_only"] == "1":
        return "loading branch only"
    return " and ".join(changed(r, base)) or "other"


def label(r, base):
    text = {"particles": f"{r['particles']}", "punch speed": f"{float(r['speed_mm_s']):g} mm/s",
            "dt safety": f"x{float(r['time_step_safety']):g}", "specimens": f"K={r['specimens']}"}
    return ", ".join(text[n] for n in changed(r, base)) or f"{r['particles']}, {float(r['speed_mm_s']):g} mm/s"


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
