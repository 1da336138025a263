#!/usr/bin/python3
"""Assembles the main job's report (results/main/report.md) from the calibration and prediction outputs.

Usage: main_report.py RESULTS_DIR    (RESULTS_DIR holds calibration/ and prediction/)
"""
import os
import sys
import tomllib


def what_the_curve_determines(fit):
    """The calibration's verdicts and whether its starts agree, so that the summary does not hide them."""
    lines = []
    starts = fit.get("starts", {})
    if starts.get("count", 1) > 1:
        agree = "agree" if starts.get("agree") else "**do not agree** (the cost has more than one valley)"
        lines += [f"{starts['count']} starts of the simplex (the paper's values and the best of a "
                  f"{starts.get('global_points', 0)}-point design over the bounds): they {agree}.", ""]
    intervals = {k: v for k, v in fit.get("interval", {}).items() if isinstance(v, dict)}
    if intervals:
        lines += ["| parameter | verdict | interval | reason |", "|---|---|---|---|"]
        for name, iv in intervals.items():
            span = f"{iv['lower']:.4g} .. {iv['upper']:.4g}" if "lower" in iv else "none"
            lines.append(f"| {name} | {iv['verdict']} | {span} | {iv['reason']} |")
        lines.append("")
    return lines


def posterior_summary(fit):
    """The posterior's medians and 90 % credible intervals (calibration/report.md has the rest)."""
    post = fit.get("posterior")
    if not post:
        return []
    lines = [f"Posterior from the measured curve's spread and a model error of {post['model_error_MPa']:.3g} MPa "
             f"({post['effective_points']:.3g} effective of {post['data_points']} points; corner plot "
             "[calibration/posterior.png](calibration/posterior.png)):", "",
             "| parameter | median | 90 % credible interval | |", "|---|---|---|---|"]
    for name, q in post.items():
        if isinstance(q, dict):
            cut = "cut by the region sampled" if q.get("cut_by_region") else ""
            lines.append(f"| {name} | {q['median']:.4g} | {q['lower_90']:.4g} .. {q['upper_90']:.4g} | {cut} |")
    return lines + [""]


def main(out):
    cal = os.path.join(out, "calibration")
    pred = os.path.join(out, "prediction")
    with open(os.path.join(cal, "fitted.toml"), "rb") as f:
        fitted = tomllib.load(f)
    model, fit = fitted["model"], fitted["fit"]
    law = model["bond_law"]
    params = model.get(law, {})
    lines = [
        "# aerobpm main job: calibrate on 5 g/L, predict 0.5 and 1 g/L",
        "",
        "**The curves used here are reconstructions, not measurements**: `configs/curves/` holds curves rebuilt from",
        "the features the paper (Dosta, Jarolin, Gurikov, Molecules 2019) states in its text, with assumed densities.",
        "Replace them with measured curves for real work.",
        "",
        "## Calibration (5 g/L)",
        "",
        f"Bond law `{law}`; fitted parameters:",
        "",
        "| parameter | value |",
        "|---|---|",
    ]
    lines += [f"| {k} | {v:.6g} |" for k, v in params.items()]
    lines += [
        f"| bond Young's modulus E_b (MPa) | {model['bond_youngs_modulus_MPa']:.6g} |",
        "",
        f"Measured modulus {fit['measured_modulus_MPa']:.4g} MPa, simulated {fit['simulated_modulus_MPa']:.4g} MPa. "
        f"Eq. 3 cost {fit['cost_MPa']:.4g} MPa ({100 * fit['relative_cost']:.2f} % of the area under the measured "
        f"curve), from {fit['start_cost_MPa']:.4g} MPa at the paper's parameters; {fit['evaluations']} simplex "
        f"evaluations ({fit['stop_reason']}).",
        "",
    ]
    lines += what_the_curve_determines(fit)
    lines += posterior_summary(fit)
    lines += [
        "![calibration](calibration/fit.png)",
        "",
        "![cost history](calibration/cost.png)",
        "",
        "Details: [calibration/report.md](calibration/report.md).",
        "",
    ]
    with open(os.path.join(pred, "prediction.md")) as f:
        body = f.read().split("\n", 1)[1].replace("](prediction.png)", "](prediction/prediction.png)")
    lines += ["## Prediction across densities", body]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
