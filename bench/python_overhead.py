#!/usr/bin/env python3
"""The cost of calling the kernel from Python: the wall time of aerobpm.compress on a 300-particle specimen
against the time the C++ ensemble itself reports (result.wall_seconds), and the time of reading the arrays.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--repeats 5]
"""
import argparse
import pathlib
import statistics
import time

import aerobpm

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    specimen = aerobpm.generate(ROOT / "configs/specimens/cg_300.toml", seed=1)
    model = aerobpm.Model()
    protocol = aerobpm.Compression({"compression": {"max_strain": 0.1, "punch_speed_mm_s": 8000.0}})
    aerobpm.compress(specimen, model, protocol)  # warm up
    overheads, kernels = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        r = aerobpm.compress(specimen, model, protocol)
        c = r.curve
        arrays = (c.strain, c.stress, c.std, c.branch, r.runs[0].final_state.positions, r.runs[0].summary.as_dict())
        call = time.perf_counter() - t0
        kernels.append(r.wall_seconds)
        overheads.append(call - r.wall_seconds)
    k, o = statistics.median(kernels), statistics.median(overheads)
    print(f"{len(arrays)} results read; run {k * 1e3:.1f} ms (C++), call overhead {o * 1e3:.3f} ms "
          f"= {100 * o / k:.3f} % (median of {args.repeats})")


if __name__ == "__main__":
    main()
