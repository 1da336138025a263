"""A joint calibration through Python: `CalibrationResult.joint` holds what fitted.toml's [fit.joint.<name>] tables
hold, and the command line writes the same files to the last byte."""
import shutil
import tomllib

import aerobpm
from conftest import COMPRESS_SMALL, run_cli, write_small_calibration


def test_joint_curve_in_python_equals_the_files(tmp_path):
    # The measured curve twice: the joint curve (at the same density: moduli x 1) runs exactly the measured curve's
    # runs, so at every point its distance is the measured curve's and the cost twice that.
    run_cli("compress", COMPRESS_SMALL, "-o", tmp_path / "target")
    shutil.copy(tmp_path / "target" / "compression.csv", tmp_path / "again.csv")
    config = tmp_path / "joint.toml"
    write_small_calibration(config, tmp_path / "target" / "compression.csv", f"""fit = ["yield_strain"]
fit_modulus = false
global_points = 0
starts = 1
max_evaluations = 6
restarts = 0
noise_samples = 0
assess_uncertainty = false
loading_first = false
max_consistency_rounds = 0
[calibration.bounds]
yield_strain = [0.005, 0.2]
[[calibration.curve]]
measured_curve = "{tmp_path}/again.csv"
weight = 0.5
""")
    r = aerobpm.calibrate(config, output=tmp_path / "py")
    run_cli("calibrate", config, "-o", tmp_path / "cli")
    for name in ("fitted.toml", "joint_again.csv"):  # history.csv has wall times
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert len(r.joint) == 1
    j = r.joint[0]
    assert j["name"] == "again" and j["experiment"] == "compression" and j["modulus_ratio"] == 1.0
    assert j["weight"] == 0.5 and j["scale"] == 0.5
    assert r.cost.total == j["distance"].total * 1.5
    table = tomllib.loads((tmp_path / "py" / "fitted.toml").read_text())["fit"]["joint"]["again"]
    assert table["distance"] == float(f"{j['distance'].total * 1e-6:.10g}")
    assert j["curve"].load.strain.size > 10
