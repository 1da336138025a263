#!/usr/bin/env python3
"""The wall time of aerobpm's commands over R MPI ranks, from the time of one run and the dependency structure of
each command (docs/cluster.md). Prints Markdown tables of speed-up and efficiency for R = 1 .. 256.

Every rank runs one specimen run at a time (one OpenMP thread per rank, or a fixed number of threads per rank:
the model counts runs, not cores). A batch of N independent runs on R ranks takes ceil(N / R) run times
(round-robin, all runs of a batch about equally long); what a batch waits for cannot start before it ends.

  calibrate: step 1 (m sequential ensembles of K short runs), one batch with the start's noise points, the global
             design and the first simplex of the first start, one batch with the first simplices of the other
             starts, then each start's Nelder-Mead steps one evaluation (K runs) after the other, each restart's
             simplex as a batch, and the assessment's noise and design points as a batch. A first simplex comes
             whole from its batch when all 2^n candidate vertices fit (speculates()); else its first vertex does
             and the other n - 1 follow one by one.
  profile:   all points x K runs in one batch.
  study:     the settings in rounds of R, each round as long as its longest setting.

  scripts/scaling_model.py [--run SECONDS] [--modulus-run SECONDS] [--comm SECONDS]
"""
import argparse
import math

RANKS = [1, 2, 4, 8, 16, 32, 64, 128, 256]


def batch(items, ranks, seconds):
    return math.ceil(items / ranks) * seconds if items else 0.0


def speculates(ranks, k, n):
    """Whether the calibration evaluates every candidate vertex of a first simplex ahead (objective.cpp)."""
    return ranks > 1 and math.ceil(2 ** n * k / ranks) <= (n + 1) * math.ceil(k / ranks)


def calibrate_time(ranks, run, modulus_run, comm, k, n, global_points, starts, noise, evaluations, restarts,
                   modulus_runs, assess=True):
    """Wall time of a calibration over `ranks` ranks; `evaluations` per start, `restarts` used per start."""
    one = batch(k, ranks, run) + comm  # one evaluation on its own
    # A first simplex: its start is logged already; ahead come all 2^n - 1 candidate vertices, or the first
    # vertex only, and the vertices not evaluated ahead follow one by one.
    spec = speculates(ranks, k, n)
    ahead = 2 ** n - 1 if spec else 1
    later = 0 if spec else n - 1
    t = modulus_runs * (batch(k, ranks, modulus_run) + comm)
    t += batch(((1 + noise if noise else 0) + global_points + ahead) * k, ranks, run) + comm
    if starts > 1:
        t += batch((starts - 1) * ahead * k, ranks, run) + comm
    # Per start: the start (replayed) and the first simplex, then every other evaluation waits for the one before;
    # a restart replays its start and evaluates its simplex the same way.
    steps = evaluations - (1 + restarts) * (n + 1)
    t += starts * ((later + steps) * one + restarts * (batch(ahead * k, ranks, run) + comm + later * one))
    if assess:
        design = 3 + 2 * n + n * (n - 1) // 2
        t += batch(design * k, ranks, run) + comm
    return t


def profile_time(ranks, run, comm, k, points):
    return batch(points * k, ranks, run) + comm


def expected_cost(particles, speed, safety, specimens, loading_only):
    """StudySetting::expected_cost: the order the study runs its settings in over several ranks."""
    return particles ** (4 / 3) * specimens / (speed * safety) * (0.5 if loading_only else 1.0)


def study_time(ranks, settings):
    """settings: (expected cost, measured seconds); rounds of R, the longest expected first when R > 1."""
    order = sorted(settings, key=lambda s: -s[0]) if ranks > 1 else settings
    seconds = [s[1] for s in order]
    return sum(max(seconds[i:i + ranks]) for i in range(0, len(seconds), ranks))


def table(title, times):
    t1 = times[0]
    lines = [f"**{title}** (T(1) = {t1 / 60:.1f} min)", "",
             "| R | wall time | speed-up | efficiency |", "|---|---|---|---|"]
    for r, t in zip(RANKS, times):
        lines.append(f"| {r} | {t / 60:.1f} min | {t1 / t:.2f} | {100 * t1 / t / r:.0f} % |")
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", type=float, default=20.0, help="seconds of one specimen's full load/unload run")
    p.add_argument("--modulus-run", type=float, default=5.0, help="seconds of one step-1 (elastic, loading) run")
    p.add_argument("--comm", type=float, default=0.05, help="seconds of one gather of results between ranks")
    a = p.parse_args()
    run, mod, comm = a.run, a.modulus_run, a.comm

    def calib(**kw):
        return [calibrate_time(r, run, mod, comm, **kw) for r in RANKS]

    print(table("main job's calibration: K = 2, n = 3, no global phase, 1 start, 60 evaluations, 2 restarts",
                calib(k=2, n=3, global_points=0, starts=1, noise=3, evaluations=60, restarts=2, modulus_runs=2)))
    print(table("default global phase: K = 2, 12 design points, 2 starts of 60 evaluations, 2 restarts each",
                calib(k=2, n=3, global_points=12, starts=2, noise=3, evaluations=60, restarts=2, modulus_runs=2)))
    print(table("material fidelity: K = 8 specimens, 12 design points, 4 starts of 60 evaluations",
                calib(k=8, n=3, global_points=12, starts=4, noise=3, evaluations=60, restarts=2, modulus_runs=2)))
    print(table("profile: 25 points (3 parameters x 8 steps + the optimum), K = 2",
                [profile_time(r, run, comm, 2, 25) for r in RANKS]))
    # The full fidelity grid of docs/fidelity.md (seconds on two threads each), in the order the study runs it:
    # (particles, speed mm/s, time-step safety, specimens, loading only, measured wall time).
    full_grid = [(20000, 1000, 0.8, 1, False, 1013.0), (1000, 2000, 0.8, 1, False, 11.5),
                 (2000, 2000, 0.8, 1, False, 29.4), (5000, 2000, 0.8, 1, False, 68.3),
                 (10000, 2000, 0.8, 1, False, 198.6), (50000, 2000, 0.8, 1, False, 2100.4),
                 (1000, 8000, 0.8, 1, False, 3.9), (1000, 4000, 0.8, 1, False, 5.9), (1000, 1000, 0.8, 1, False, 17.8),
                 (1000, 500, 0.8, 1, False, 33.7), (1000, 2000, 0.4, 1, False, 18.3), (1000, 2000, 0.8, 3, False, 21.2),
                 (1000, 2000, 0.8, 5, False, 32.5), (98986, 2000, 0.8, 1, True, 4009.3),
                 (2000, 1000, 0.8, 1, False, 51.0), (5000, 1000, 0.8, 1, False, 121.3)]
    settings = [(expected_cost(*s[:5]), s[5]) for s in full_grid]
    print(table("full fidelity grid: 16 settings, the 99k-particle loading alone 4,009 s of its 7,736 s",
                [study_time(r, settings) for r in RANKS]))


if __name__ == "__main__":
    main()
