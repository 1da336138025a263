"""The posterior of a calibration through Python: `CalibrationResult.posterior` holds what fitted.toml's
[fit.posterior] tables and posterior.csv hold, and the command line writes the same files to the last byte."""
import tomllib

import numpy as np
import pytest

import aerobpm
from conftest import CG300, COMPRESS_SMALL, SOURCE, run_cli, write_small_calibration

NAMES = ["yield_strain", "softening_ratio"]


@pytest.fixture(scope="module")
def fit(tmp_path_factory):
    """A small calibration with its posterior, through Python (py/) and the command line (cli/)."""
    tmp_path = tmp_path_factory.mktemp("posterior")
    run_cli("compress", COMPRESS_SMALL, "-o", tmp_path / "target")
    config = tmp_path / "calibration.toml"
    write_small_calibration(config, tmp_path / "target" / "compression.csv", f"""fit = {NAMES}
fit_modulus = false
global_points = 0
starts = 1
max_evaluations = 12
restarts = 0
noise_samples = 0
replicate_samples = 3
valley_runs = 0
loading_first = false
max_consistency_rounds = 0
posterior_runs = 8
posterior_checks = 2
[calibration.bounds]
yield_strain = [0.005, 0.2]
softening_ratio = [-3.0, -0.01]
""")
    r = aerobpm.calibrate(config, output=tmp_path / "py")
    run_cli("calibrate", config, "-o", tmp_path / "cli")
    return tmp_path, r


def test_posterior_in_python_equals_the_files(fit):
    tmp_path, r = fit
    for name in ("fitted.toml", "posterior.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()

    p = r.posterior
    assert p is not None and list(p["parameters"]) == NAMES
    assert p["samples"].shape == (2000, 2) and p["runs"] in (8, 16) and len(p["checks"]) == 2
    table = tomllib.loads((tmp_path / "py" / "fitted.toml").read_text())["fit"]["posterior"]
    for name in NAMES:
        q = p["parameters"][name]
        assert q["lower_90"] <= q["median"] <= q["upper_90"]
        assert table[name]["median"] == float(f"{q['median']:.6g}")
        lo, hi = q["region"]
        assert lo <= p["samples"][:, NAMES.index(name)].min() and p["samples"][:, NAMES.index(name)].max() <= hi
    c = np.array(p["correlation"])
    assert np.allclose(np.diag(c), 1.0) and np.allclose(c, c.T)
    assert r.files["posterior_csv"] == str(tmp_path / "py" / "posterior.csv")
    rows = [line for line in (tmp_path / "py" / "posterior.csv").read_text().splitlines() if not line.startswith("#")]
    assert rows[0].split(",") == NAMES
    samples = np.array([[float(v) for v in line.split(",")] for line in rows[1:]])
    assert np.allclose(samples, p["samples"], rtol=1e-9)


def test_prediction_band_from_the_posterior_in_python_equals_the_cli(fit):
    """The band of `predict` ([prediction] band_samples) from the posterior's samples: through Python the same files
    as the command line's; the report gives the median curve's distance and the share of measured points inside."""
    tmp_path, _ = fit
    prediction = tmp_path / "prediction.toml"
    prediction.write_text(f"""[specimen]
config = "{CG300}"
seeds = [1]
[compression]
max_strain = 0.05
punch_speed_mm_s = 8000.0
[prediction]
model = "{tmp_path}/cli/fitted.toml"
reference_density_kg_m3 = 66.3
band_samples = 3
[prediction.power_law]
a = 1.0
b = 2.0
[[prediction.target]]
name = "same"
density_kg_m3 = 66.3
measured_curve = "{tmp_path}/target/compression.csv"
""")
    run_cli("predict", prediction, "-o", tmp_path / "pcli")
    items = aerobpm.predict(prediction, output=tmp_path / "ppy")
    band = items[0].band
    assert band["samples"] == 3 and 0.0 <= band["inside_share"] <= 1.0 and band["median_cost"] is not None
    assert np.all(np.asarray(band["lower"].load.stress) <= np.asarray(band["upper"].load.stress))
    for name in ("prediction.md", "band_same.csv"):
        assert (tmp_path / "ppy" / name).read_bytes() == (tmp_path / "pcli" / name).read_bytes()
    report = (tmp_path / "pcli" / "prediction.md").read_text()
    assert "**Prediction bands** from 3 samples" in report and "| same | " in report
    rows = [line.split(",") for line in (tmp_path / "pcli" / "band_same.csv").read_text().splitlines()
            if line and not line.startswith("#")][1:]
    assert rows and all(float(r[1]) <= float(r[2]) <= float(r[3]) for r in rows)


def test_main_report_gives_the_posterior(fit, tmp_path):
    """scripts/main_report.py puts the posterior's medians and 90 % intervals beside the verdicts."""
    import shutil
    import subprocess
    import sys

    fit_dir, _ = fit
    shutil.copytree(fit_dir / "cli", tmp_path / "calibration")
    (tmp_path / "prediction").mkdir()
    (tmp_path / "prediction" / "prediction.md").write_text("# Prediction\nbody\n")
    subprocess.run([sys.executable, SOURCE / "scripts" / "main_report.py", tmp_path], check=True)
    report = (tmp_path / "report.md").read_text()
    posterior = tomllib.loads((tmp_path / "calibration" / "fitted.toml").read_text())["fit"]["posterior"]
    assert "| parameter | median | 90 % credible interval | |" in report
    for name in NAMES:
        q = posterior[name]
        assert f"| {name} | {q['median']:.4g} | {q['lower_90']:.4g} .. {q['upper_90']:.4g} |" in report
