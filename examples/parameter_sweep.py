#!/usr/bin/env python3
"""A parameter sweep: the compression of one specimen for several yield strains, the curves in one figure.

    PYTHONPATH=build/python /usr/bin/python3 examples/parameter_sweep.py -o sweep.png [--values 0.02 0.035 0.05]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import aerobpm

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="sweep.png", help="the figure (PNG)")
    parser.add_argument("--specimen", default=ROOT / "configs/specimens/cg_300.toml", help="specimen config")
    parser.add_argument("--parameter", default="yield_strain", help="the bond-law parameter swept")
    parser.add_argument("--values", type=float, nargs="+", default=[0.02, 0.035, 0.05])
    parser.add_argument("--max-strain", type=float, default=0.2)
    parser.add_argument("--speed", type=float, default=8000.0, help="punch speed, mm/s")
    args = parser.parse_args()

    specimen = aerobpm.generate(args.specimen, seed=1)
    protocol = aerobpm.Compression({"compression": {"max_strain": args.max_strain, "punch_speed_mm_s": args.speed}})
    model = aerobpm.Model()
    fig, ax = plt.subplots(figsize=(6, 4))
    for value in args.values:
        result = aerobpm.compress(specimen, model.with_params({args.parameter: value}), protocol)
        c = result.curve
        ax.plot(c.strain, c.stress * 1e-6, label=f"{args.parameter} = {value:g}")
        print(f"{args.parameter} = {value:g}: peak {c.load.stress.max() * 1e-6:.4g} MPa, "
              f"residual strain {result.runs[0].summary.residual_strain:.4f}")
    ax.set_xlabel("strain")
    ax.set_ylabel("stress (MPa)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
