"""Shared fixtures of the Python module's tests: the source tree, the command line and small specimens.

CTest runs them with PYTHONPATH=<build>/python and AEROBPM_EXECUTABLE=<build>/app/aerobpm (tests/CMakeLists.txt).
"""
import os
import pathlib
import re
import subprocess

import pytest

import aerobpm

SOURCE = pathlib.Path(__file__).resolve().parents[2]
CG300 = SOURCE / "configs" / "specimens" / "cg_300.toml"
COMPRESS_SMALL = SOURCE / "tests" / "data" / "compress_small.toml"


def write_small_calibration(path, target, calibration, youngs_mpa=100.0):
    """Writes a calibration of the cg_300 specimen (seed 1) to 5 % strain at 8 m/s against the curve `target`: the
    [calibration] keys after measured_curve, and any tables after them, as the text `calibration`. Returns path."""
    path.write_text(f"""[specimen]
config = "{CG300}"
seeds = [1]
[model]
bond_youngs_modulus_MPa = {youngs_mpa}
[compression]
max_strain = 0.05
punch_speed_mm_s = 8000.0
[calibration]
measured_curve = "{target}"
{calibration}""")
    return path


def executable():
    path = os.environ.get("AEROBPM_EXECUTABLE")
    if not path:
        pytest.fail("AEROBPM_EXECUTABLE is not set: run these tests through ctest, or set it to build/app/aerobpm")
    return path


def run_cli(*args, check=True):
    """Runs the command line; returns the completed process (stdout and stderr as text)."""
    done = subprocess.run([executable(), *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        pytest.fail(f"aerobpm {' '.join(map(str, args))} failed ({done.returncode}):\n{done.stderr}")
    return done


def cli_error(*args):
    """The message the command line prints for a failing command (its last stderr line, without the log prefix)."""
    done = run_cli(*args, check=False)
    assert done.returncode == 1, done.stderr
    line = done.stderr.strip().splitlines()[-1]
    prefix = re.match(r"^\[[^\]]*\] \[[a-z]+\] ", line)  # spdlog's "[time] [error] "
    return line[prefix.end():] if prefix else line


@pytest.fixture(scope="session")
def specimen300():
    return aerobpm.generate(CG300, seed=1)
