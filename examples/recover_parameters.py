#!/usr/bin/env python3
"""Known-parameter recovery: a synthetic target curve made by aerobpm.compress from known bond-law parameters,
then scipy's Nelder-Mead over aerobpm.cost from another start, to see how close it gets back.

    PYTHONPATH=build/python /usr/bin/python3 examples/recover_parameters.py [--evaluations 40]
"""
import argparse
import pathlib

import numpy as np
import scipy.optimize

import aerobpm

ROOT = pathlib.Path(__file__).resolve().parents[1]
NAMES = ["yield_strain", "softening_ratio"]
TRUTH = {"yield_strain": 0.0352, "softening_ratio": -0.3}  # the paper's values
START = {"yield_strain": 0.045, "softening_ratio": -0.2}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--specimen", default=ROOT / "configs/specimens/cg_300.toml", help="specimen config")
    parser.add_argument("--max-strain", type=float, default=0.1)
    parser.add_argument("--speed", type=float, default=8000.0, help="punch speed, mm/s")
    parser.add_argument("--evaluations", type=int, default=40, help="Nelder-Mead's budget of cost evaluations")
    args = parser.parse_args()

    specimen = aerobpm.generate(args.specimen, seed=1)
    protocol = aerobpm.Compression({"compression": {"max_strain": args.max_strain, "punch_speed_mm_s": args.speed}})
    model = aerobpm.Model()
    target = aerobpm.compress(specimen, model.with_params(TRUTH), protocol).curve

    # The simplex works on x / start, so that both parameters move by comparable relative steps.
    scale = np.array([START[n] for n in NAMES])
    history = []

    def cost(x):
        c = aerobpm.cost(x * scale, target, specimen, model, protocol, names=NAMES)
        history.append(c)
        return c

    fit = scipy.optimize.minimize(cost, np.ones(len(NAMES)), method="Nelder-Mead",
                                  options={"maxfev": args.evaluations, "xatol": 1e-3, "fatol": 0.0,
                                           "initial_simplex": np.array([[1, 1], [1.1, 1], [1, 1.1]])})
    area = aerobpm.area(target)
    print(f"{len(history)} evaluations; cost {history[0] / area:.4%} of the area at the start, "
          f"{fit.fun / area:.4%} at the end")
    for name, value in zip(NAMES, fit.x * scale):
        print(f"{name:16s} truth {TRUTH[name]:+.5f}  start {START[name]:+.5f}  found {value:+.5f}")


if __name__ == "__main__":
    main()
