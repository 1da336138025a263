"""aerobpm.compress and aerobpm.bend give the command line's results bit for bit (its HDF5 files hold the SI
doubles); the progress callback is called; the summary and the final state are there."""
import threading

import h5py
import numpy as np
import pytest

import aerobpm
from conftest import COMPRESS_SMALL, SOURCE, run_cli
from test_specimens import same_bits


@pytest.fixture(scope="module")
def cli_result(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    run_cli("compress", COMPRESS_SMALL, "-o", out)
    return out / "compression.h5"


@pytest.fixture(scope="module")
def python_result():
    setup = aerobpm.read_compression(COMPRESS_SMALL)
    calls = []
    result = aerobpm.compress(setup.specimens(), setup.model, setup.protocol,
                              progress=lambda task, fraction, status: calls.append((task, fraction, status,
                                                                                    threading.get_ident())))
    return result, calls


def test_curve_and_final_state_equal_the_cli_bit_for_bit(cli_result, python_result):
    result, _ = python_result
    with h5py.File(cli_result) as f:
        for branch in ("load", "unload"):
            mine = getattr(result.curve, branch)
            assert len(mine) > 5
            assert same_bits(mine.strain, f[f"curve/mean/{branch}/x"][()])
            assert same_bits(mine.stress, f[f"curve/mean/{branch}/y"][()])
            assert same_bits(mine.std, f[f"curve/mean/{branch}/y_std"][()])
            assert same_bits(getattr(result.runs[0].curve, branch).stress, f[f"curve/specimen_0/{branch}/y"][()])
        state, g = result.runs[0].final_state, f["final_state/specimen_0"]
        assert same_bits(state.positions, g["position"][()])
        assert same_bits(state.bond_strain, g["bond_strain"][()])
        assert same_bits(state.bond_status, g["bond_status"][()])
        assert same_bits(state.bonds, g["bond_particles"][()])


def test_the_joined_curve_is_the_csv_layout(python_result):
    c = python_result[0].curve
    n_load, n_unload = len(c.load), len(c.unload)
    assert c.strain.shape == c.stress.shape == c.std.shape == c.branch.shape == (n_load + n_unload,)
    assert list(c.branch[:n_load]) == ["load"] * n_load and list(c.branch[n_load:]) == ["unload"] * n_unload
    assert same_bits(c.stress[:n_load], c.load.stress) and same_bits(c.strain[n_load:], c.unload.strain)
    assert np.all(c.std == 0.0)  # one specimen


def test_progress_summary_and_release(python_result):
    result, calls = python_result
    fractions = [f for _, f, _, _ in calls]
    assert len(calls) >= 5 and fractions == sorted(fractions) and fractions[-1] == 1.0
    assert all(task == 0 for task, _, _, _ in calls) and "strain" in calls[0][2]
    s = result.runs[0].summary
    assert s.particles == 300 or abs(s.particles - 300) < 10
    assert s.steps > 0 and 0.0 < s.residual_strain < 0.05 and s.turn_strain >= 0.05
    assert s.as_dict()["steps"] == s.steps and "residual_strain=" in repr(s)


def test_bending_equals_the_cli(tmp_path):
    config = tmp_path / "bend.toml"  # one ~2,000-particle beam, 0.1 mm of deflection
    config.write_text(f"""[specimen]
config = "{SOURCE}/configs/specimens/bending_cg_2k.toml"
seeds = [1]
[bending]
max_displacement_mm = 0.1
punch_speed_mm_s = 2000.0
spacing_mm = 0.02
""")
    run_cli("bend", config, "-o", tmp_path)
    setup = aerobpm.read_bending(config)
    result = aerobpm.bend(setup.specimens(), setup.model, setup.protocol)
    with h5py.File(tmp_path / "bending.h5") as f:
        assert same_bits(result.curve.load.stress, f["curve/mean/load/y"][()])
        assert same_bits(result.runs[-1].final_state.positions,
                         f[f"final_state/specimen_{len(result.runs) - 1}/position"][()])
