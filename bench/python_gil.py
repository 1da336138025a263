#!/usr/bin/env python3
"""Shows that aerobpm.compress releases the GIL, two ways:
- the same compressions from two Python threads at once and from one thread after the other, each run on one
  OpenMP thread (OMP_NUM_THREADS=1, set below): on two free cores two threads take the time of one run if the GIL
  is released, twice that if it were held;
- a pure-Python counting loop in another thread while the main thread compresses, against while it sleeps: the
  loop keeps counting if the GIL is released (at the rate its share of the cores allows), and stops if it were
  held. This one holds on a loaded machine too.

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
    t0, cpu0 = time.perf_counter(), time.process_time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    # CPU time over wall time counts the threads that ran at once: with the GIL held it could not exceed 1.
    print(f"{2 * args.runs} compressions of 300 particles: one thread {serial:.2f} s, two threads {parallel:.2f} s, "
          f"speed-up {serial / parallel:.2f}; CPU / wall time with two threads {cpu / parallel:.2f} "
          f"(2 with the GIL released and two free cores, at most 1 with it held); load average "
          f"{os.getloadavg()[0]:.1f}")
    loop_during_runs(specimen, protocol, 2 * args.runs)


def counting_rate(busy, seconds):
    """Counts per second of a Python loop in a thread while busy() runs (or the main thread sleeps)."""
    stop, count = threading.Event(), [0]

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    t0 = time.perf_counter()
    if busy is None:
        time.sleep(seconds)
    else:
        busy()
    elapsed = time.perf_counter() - t0
    stop.set()
    t.join()
    return count[0] / elapsed, elapsed


def loop_during_runs(specimen, protocol, runs):
    busy_rate, seconds = counting_rate(lambda: [aerobpm.compress(specimen, None, protocol) for _ in range(runs)], 0)
    idle_rate, _ = counting_rate(None, seconds)
    # The counterfactual: aerobpm.distance keeps the GIL (a short computation), here made long by its grid.
    curve = aerobpm.compress(specimen, None, protocol).curve
    held_rate, held_seconds = counting_rate(lambda: aerobpm.distance(curve, curve, grid_points=20_000_000), 0)
    print(f"a Python loop in another thread counts {busy_rate:.3g}/s during {seconds:.2f} s of compressions, "
          f"{idle_rate:.3g}/s while the main thread sleeps (ratio {busy_rate / idle_rate:.2f}), {held_rate:.3g}/s "
          f"during {held_seconds:.2f} s of a call that holds the GIL (ratio {held_rate / idle_rate:.2f})")


if __name__ == "__main__":
    main()
