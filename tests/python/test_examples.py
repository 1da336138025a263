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


def test_recovery_lowers_the_cost_and_moves_towards_the_truth():
    out = run_example("recover_parameters.py", "--max-strain", "0.06", "--evaluations", "10")
    start, end = map(float, re.search(r"cost ([\d.]+)% of the area at the start, ([\d.]+)% at the end", out).groups())
    assert end < start
    found = float(re.search(r"yield_strain\s+truth \+0.03520\s+start \+0.04500\s+found ([+-][\d.]+)", out).group(1))
    assert abs(found - 0.0352) < abs(0.045 - 0.0352)


def test_sweep_writes_the_figure(tmp_path):
    png = tmp_path / "sweep.png"
    out = run_example("parameter_sweep.py", "-o", png, "--values", "0.02", "0.05", "--max-strain", "0.08")
    peaks = [float(p) for p in re.findall(r"peak ([\d.e+-]+) MPa", out)]
    assert len(peaks) == 2 and peaks[0] < peaks[1]  # a later yield carries more stress
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
