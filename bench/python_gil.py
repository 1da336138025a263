#!/usr/bin/env python3
"""Shows that aerobpm.compress releases the GIL: the same compressions from two Python threads at once and from
one thread after the other. Each run on one OpenMP thread (OMP_NUM_THREADS=1, set below), so that on two cores
two threads take about the time of one run if the GIL is released, and twice that if it were held.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_gil.py [--runs 2]
"""
import argparse
import os

os.environ["OMP_NUM_THREADS"] = "1"  # before the module loads OpenMP

import pathlib
import threading
import time

import aerobpm

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=2, help="runs per thread")
    args = parser.parse_args()
    specimen = aerobpm.generate(ROOT / "configs/specimens/cg_300.toml", seed=1)
    protocol = aerobpm.Compression({"compression": {"max_strain": 0.1, "punch_speed_mm_s": 8000.0}})

    def work():
        for _ in range(args.runs):
            aerobpm.compress(specimen, None, protocol)

    work()  # warm up
    t0 = time.perf_counter()
    work()
    work()
    serial = time.perf_counter() - t0
    threads = [threading.Thread(target=work) for _ in range(2)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    print(f"{2 * args.runs} compressions of 300 particles: one thread {serial:.2f} s, two threads {parallel:.2f} s, "
          f"speed-up {serial / parallel:.2f} (2 if the GIL is released and two cores are free, 1 if it is held)")


if __name__ == "__main__":
    main()
