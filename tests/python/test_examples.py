"""The two example scripts run on a small specimen and do what they say."""
import os
import re
import subprocess
import sys

from conftest import SOURCE


def run_example(name, *args):
    done = subprocess.run([sys.executable, str(SOURCE / "examples" / name), *map(str, args)], capture_output=True,
                          text=True, env=os.environ)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_recovery_finds_the_known_parameters():
    out = run_example("recover_parameters.py", "--evaluations", "40")  # ~300 particles to 10 % strain, ~10 s
    start, end = map(float, re.search(r"cost ([\d.]+)% of the area at the start, ([\d.]+)% at the end", out).groups())
    assert start > 10.0 and end < 0.5
    for name, truth in (("yield_strain", 0.0352), ("softening_ratio", -0.3)):
        found = float(re.search(name + r"\s+truth \S+\s+start \S+\s+found ([+-][\d.]+)", out).group(1))
        assert abs(found - truth) < 0.02 * abs(truth), (name, found)


def test_sweep_writes_the_figure(tmp_path):
    png = tmp_path / "sweep.png"
    out = run_example("parameter_sweep.py", "-o", png, "--values", "0.02", "0.05", "--max-strain", "0.08")
    peaks = [float(p) for p in re.findall(r"peak ([\d.e+-]+) MPa", out)]
    assert len(peaks) == 2 and peaks[0] < peaks[1]  # a later yield carries more stress
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
