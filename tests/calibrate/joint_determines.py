#!/usr/bin/env python3
"""What each added curve determines (docs/calibration.md, "Joint calibration").

At known points (E_b 20 MPa, the 300-particle specimen of seed 171, 2 m/s) synthetic curves are made with
`aerobpm compress` and `aerobpm bend`: the 5 g/L compression (66.3 kg/m^3), the 1 g/L compression (53 kg/m^3, the
moduli scaled by Eq. 1 with the paper's a and b and the punch speed by the square root of that ratio, as the joint
calibration scales them) and a three-point bending to 4 mm and back on a ~500-particle beam. Each point is calibrated
three times (the truth moved by +8 %, -8 %, +15 %), with the default route but one start and no global phase:
against the 5 g/L curve alone, with the 1 g/L curve, with the bending curve; and each of these again from that
start x (1 + r 1e-9), r = 1 .. replicates - 1: a different realisation of every run, whose intervals say how much a
single calibration's posterior moves by itself. The table gives each run's verdicts and 90 % credible intervals.

It checks what the joint calibration promises: the truth inside the 90 % interval of every parameter in >= 90 % of
the runs, and an added curve narrows or keeps each interval within the posterior's own spread: a curve widens an
interval only when every replicate's width with it exceeds every replicate's width with the 5 g/L curve alone.

usage: joint_determines.py AEROBPM SOURCE_DIR WORK_DIR [--points K] [--jobs J] [--replicates R (default 2)]
"""
import concurrent.futures
import os
import subprocess
import sys
import tomllib

RATIO = (53.0 / 66.3) ** 3.11  # Eq. 1 with a = -11.25, b = 3.11 between 1 g/L and 5 g/L
# (eps_y, beta, alpha): the paper's point, and recovery-sweep points whose 5 g/L curve leaves alpha open (the
# truth's profile flat in alpha) or determines all three.
POINTS = [
    (0.0352, -0.3, 30.0),
    (0.03558, -0.727, 47.0),
    (0.05117, -0.385, 68.7),
    (0.05104, -0.262, 10.0),
]
START = (1.08, 0.92, 1.15)
NAMES = ["yield_strain", "softening_ratio", "interlocking_ratio"]
COMBOS = {"5 g/L": [], "+ 1 g/L": ["c1"], "+ bending": ["cb"]}

MODEL = """[model]
bond_law = "aerogel"
bond_youngs_modulus_MPa = {E}
particle_youngs_ratio = 0.3
poisson_ratio = 0.2
particle_density_kg_m3 = 147.0
[model.aerogel]
yield_strain = {e}
softening_ratio = {b}
interlocking_ratio = {a}
[model.contact]
sliding_friction = 0.1
rolling_friction = 0.05
restitution = 0.5
"""
COMPRESSION = """[compression]
max_strain = 0.4
punch_speed_mm_s = {v}
strain_spacing = 0.002
"""
BENDING = """max_displacement_mm = 4.0
unload = true
punch_speed_mm_s = 2000.0
"""


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}); see {log}")


def with_density(src, dst, rho):
    lines = open(src).read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    body = [l for l in lines if not l.startswith("#")]
    open(dst, "w").write("\n".join(head + [f"# density_kg_m3 = {rho}"] + body) + "\n")


def truths(exe, src, d, p):
    """The three synthetic curves of point p in folder d."""
    spec = f'[specimen]\nconfig = "{src}/configs/specimens/cg_300.toml"\nseeds = [171]\n'
    beam = f'[specimen]\nconfig = "{d}/../bending_cg_500.toml"\nseeds = [1]\n'
    model = MODEL.format(E=20.0, e=p[0], b=p[1], a=p[2])
    cases = {
        "c5": ("compress", spec + model + COMPRESSION.format(v=2000.0), "compression.csv", 66.3),
        "c1": ("compress", spec + MODEL.format(E=repr(20.0 * RATIO), e=p[0], b=p[1], a=p[2]) +
               COMPRESSION.format(v=repr(2000.0 * RATIO ** 0.5)), "compression.csv", 53.0),
        "cb": ("bend", beam + model + "[bending]\n" + BENDING, "bending.csv", 66.3),
    }
    for name, (cmd, text, out, rho) in cases.items():
        if os.path.exists(f"{d}/{name}.csv"):
            continue
        open(f"{d}/truth_{name}.toml", "w").write(text + f'[output]\ndirectory = "{d}/truth_{name}"\n')
        run([exe, cmd, f"{d}/truth_{name}.toml"], f"{d}/truth_{name}.log")
        with_density(f"{d}/truth_{name}/{out}", f"{d}/{name}.csv", rho)


def calibration(d, p, src, combo, curves, replicate):
    start = [p[k] * START[k] * (1.0 + replicate * 1e-9) for k in range(3)]
    text = f'[specimen]\nconfig = "{src}/configs/specimens/cg_300.toml"\nseeds = [171]\n'
    text += MODEL.format(E=30.0, e=start[0], b=start[1], a=start[2]) + COMPRESSION.format(v=2000.0)
    text += ('[calibration]\nmeasured_curve = "c5.csv"\nglobal_points = 0\nstarts = 1\nloading_first = false\n'
             'xtol_rel = 1e-3\nftol_rel = 1e-3\nmax_evaluations = 250\n[calibration.bounds]\n'
             'yield_strain = [0.005, 0.2]\nsoftening_ratio = [-3.0, -0.01]\ninterlocking_ratio = [1.0, 300.0]\n'
             '[calibration.power_law]\na = -11.25\nb = 3.11\n')
    for c in curves:
        if c == "c1":
            text += '[[calibration.curve]]\nmeasured_curve = "c1.csv"\n'
        else:
            text += ('[[calibration.curve]]\nexperiment = "bending"\nmeasured_curve = "cb.csv"\n'
                     '[calibration.curve.specimen]\nconfig = "../bending_cg_500.toml"\nseeds = [1]\n'
                     '[calibration.curve.bending]\n' + BENDING)
    tag = combo.replace(" ", "").replace("/", "").replace("+", "with_") + (f"_r{replicate}" if replicate else "")
    text += f'[output]\ndirectory = "{d}/cal_{tag}"\n'
    path = f"{d}/cal_{tag}.toml"
    open(path, "w").write(text)
    return path, f"{d}/cal_{tag}"


def calibrate(exe, path, out):
    if not os.path.exists(f"{out}/fitted.toml"):
        run([exe, "calibrate", path], out + ".log")
    return tomllib.load(open(f"{out}/fitted.toml", "rb"))["fit"]


def main():
    exe, src, work = (os.path.abspath(a) for a in sys.argv[1:4])
    points = int(sys.argv[sys.argv.index("--points") + 1]) if "--points" in sys.argv else len(POINTS)
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    os.makedirs(work, exist_ok=True)
    beam = open(f"{src}/configs/specimens/bending_cg_2k.toml").read()
    open(f"{work}/bending_cg_500.toml", "w").write(
        beam.replace("target_particles = 2000", "target_particles = 500"))
    env_threads = {"OMP_NUM_THREADS": "1"} if jobs > 1 else {}
    os.environ.update(env_threads)
    replicates = int(sys.argv[sys.argv.index("--replicates") + 1]) if "--replicates" in sys.argv else 2
    tasks = []
    for i, p in enumerate(POINTS[:points]):
        d = f"{work}/point{i + 1}"
        os.makedirs(d, exist_ok=True)
        truths(exe, src, d, p)
        for r in range(replicates):
            for combo, curves in COMBOS.items():
                tasks.append((i, combo, r) + calibration(d, p, src, combo, curves, r))
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        fits = dict(zip([t[:3] for t in tasks], pool.map(lambda t: calibrate(exe, t[3], t[4]), tasks)))

    def width(i, combo, r, n):
        q = fits[(i, combo, r)]["posterior"][n]
        return q["upper_90"] - q["lower_90"]

    print("| point | truth | curves | replicate | verdicts | 90 % intervals | truth inside | widths / 5 g/L alone's |")
    print("|---|---|---|---|---|---|---|---|")
    inside = cases = 0
    for (i, combo, r), fit in fits.items():
        p = POINTS[i]
        post = fit["posterior"]
        verdicts = "".join(fit["interval"][n]["verdict"][0] for n in NAMES)
        ivs, ins, ratios = [], [], []
        for k, n in enumerate(NAMES):
            lo, hi = post[n]["lower_90"], post[n]["upper_90"]
            ok = lo <= p[k] <= hi
            inside += ok
            cases += 1
            ins.append("y" if ok else "**n**")
            scale = 100.0 if k == 0 else 1.0
            ivs.append(f"[{lo * scale:.4g}, {hi * scale:.4g}]" + (" %" if k == 0 else ""))
            ratios.append(f"{width(i, combo, r, n) / width(i, '5 g/L', 0, n):.2f}")
        truth = f"{100 * p[0]:.4g} %, {p[1]:.4g}, {p[2]:.4g}"
        print(f"| {i + 1} | {truth} | {combo} | {r} | {verdicts} | {'; '.join(ivs)} | {', '.join(ins)} | "
              f"{', '.join(ratios)} |")
    wider = []
    for i in range(points):
        for combo in list(COMBOS)[1:]:
            for n in NAMES:
                with_curve = [width(i, combo, r, n) for r in range(replicates)]
                alone = [width(i, "5 g/L", r, n) for r in range(replicates)]
                if min(with_curve) > max(alone):
                    wider.append(f"point {i + 1} {combo} {n}: {min(with_curve) / max(alone):.2f} x the widest alone")
    print(f"\ntruth inside the 90 % interval: {inside} of {cases}")
    for w in wider:
        print("wider with the added curve:", w)
    sys.exit(0 if inside >= 0.9 * cases and not wider else 1)


if __name__ == "__main__":
    main()
