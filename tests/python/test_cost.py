"""aerobpm.cost is the Eq. 3 cost of a calibration evaluation to the last bit: every row of a small calibration's
log (the command line's, %.17g) is recomputed from its parameters and E_b and compared exactly. aerobpm.calibrate
and aerobpm.predict write what the commands write."""
import csv

import h5py
import pytest

import aerobpm
from conftest import CG300, COMPRESS_SMALL, run_cli, write_small_calibration
from test_specimens import same_bits

NAMES = ["yield_strain", "softening_ratio"]


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    work = tmp_path_factory.mktemp("cost")
    run_cli("compress", COMPRESS_SMALL, "-o", work / "target")  # the target curve: the paper's law, E_b 100 MPa
    config = work / "calibration.toml"
    write_small_calibration(config, work / "target" / "compression.csv", f"""fit = {NAMES}
fit_modulus = false
global_points = 0
starts = 1
max_evaluations = 4
restarts = 0
noise_samples = 0
assess_uncertainty = false
loading_first = false
max_consistency_rounds = 0
[calibration.bounds]
yield_strain = [0.005, 0.2]
softening_ratio = [-3.0, -0.01]
""", youngs_mpa=80.0)
    run_cli("calibrate", config, "-o", work / "fit")
    with open(work / "fit" / "log.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#")) if r["stage"] == "simplex"]
    return config, work, rows


def test_cost_equals_the_logged_costs(calibration, specimen300):
    config, work, rows = calibration
    measured = aerobpm.read_curve(work / "target" / "compression.csv")
    model, protocol = aerobpm.Model(config), aerobpm.Compression(config)
    assert len(rows) == 4
    for row in rows:
        params = [float(row[n]) for n in NAMES]
        cost = aerobpm.cost(params, measured, specimen300, model, protocol, names=NAMES,
                            bond_youngs=float(row["bond_youngs_modulus_Pa"]))
        assert cost.hex() == float(row["cost"]).hex()


def test_cost_with_a_dict_and_the_distance(calibration, specimen300):
    config, work, rows = calibration
    measured = aerobpm.read_curve(work / "target" / "compression.csv")
    model, protocol = aerobpm.Model(config), aerobpm.Compression(config)
    params = {n: float(rows[0][n]) for n in NAMES}
    cost = aerobpm.cost(params, measured, [specimen300], model, protocol)
    run = aerobpm.compress(specimen300, model.with_params(params), protocol)
    terms = aerobpm.distance(measured, run.curve)
    assert terms.total == cost == terms.load + terms.unload
    assert float(rows[0]["cost"]) == cost  # the log's E_b is the config's: fit_modulus is off


def test_calibrate_from_python_writes_the_same_fit(calibration, tmp_path):
    config, work, _ = calibration
    r = aerobpm.calibrate(config, output=tmp_path)
    assert (tmp_path / "fitted.toml").read_text() == (work / "fit" / "fitted.toml").read_text()
    assert r.evaluations == 4 and list(r.fitted) == NAMES
    assert r.cost.total == min(r.history["cost"][r.history["stage"] == "simplex"])
    assert r.files["fitted_toml"] == str(tmp_path / "fitted.toml")


def test_predict_equals_the_cli(calibration, tmp_path):
    config, work, _ = calibration
    prediction = tmp_path / "prediction.toml"
    prediction.write_text(f"""[specimen]
config = "{CG300}"
seeds = [1]
[compression]
max_strain = 0.05
punch_speed_mm_s = 8000.0
[prediction]
model = "{work}/fit/fitted.toml"
reference_density_kg_m3 = 66.3
[prediction.power_law]
a = 1.0
b = 2.0
[[prediction.target]]
name = "half"
density_kg_m3 = 33.15
""")
    run_cli("predict", prediction, "-o", tmp_path / "cli")
    items = aerobpm.predict(prediction, output=tmp_path / "py")
    assert [p.name for p in items] == ["half"] and items[0].modulus_ratio == 0.25  # (1/2)^2
    with h5py.File(tmp_path / "cli" / "predicted_half.h5") as f:
        assert same_bits(items[0].result.curve.load.stress, f["curve/mean/load/y"][()])
    assert (tmp_path / "py" / "prediction.md").read_text() == (tmp_path / "cli" / "prediction.md").read_text()
