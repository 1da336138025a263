"""Specimens from Python are the command line's, bit for bit; their arrays are views of the C++ memory."""
import tomllib
import warnings

import h5py
import numpy as np
import pytest

import aerobpm
from conftest import CG300, run_cli


def same_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def test_generate_equals_the_cli(tmp_path, specimen300):
    run_cli("generate", CG300, "-o", tmp_path / "s.h5", "--seed", 1)
    with h5py.File(tmp_path / "s.h5") as f:
        assert same_bits(specimen300.positions, f["particles/position"][()])
        assert same_bits(specimen300.radii, f["particles/radius"][()])
        assert same_bits(specimen300.bonds, f["bonds/particles"][()])
        assert same_bits(specimen300.bond_lengths0, f["bonds/length0"][()])
        assert specimen300.stats["bonds_per_particle"] == f["stats"].attrs["bonds_per_particle"]
    loaded = aerobpm.load_specimen(tmp_path / "s.h5")
    assert same_bits(loaded.positions, specimen300.positions) and same_bits(loaded.bonds, specimen300.bonds)


def test_a_dict_config_gives_the_same_specimen(specimen300):
    config = tomllib.loads(CG300.read_text())
    from_dict = aerobpm.generate(config, seed=1)
    assert same_bits(from_dict.positions, specimen300.positions)
    assert same_bits(from_dict.bonds, specimen300.bonds)
    assert from_dict.seed == 1 and aerobpm.generate(config, seed=2).seed == 2


def test_arrays_are_read_only_views(specimen300):
    p = specimen300.positions
    assert p.shape == (len(specimen300), 3) and p.dtype == np.float64
    assert not p.flags.writeable and not p.flags.owndata and p.base is specimen300
    assert np.shares_memory(p, specimen300.positions)  # the same C++ array each time, no copy
    with pytest.raises(ValueError):
        p[0, 0] = 1.0
    n, m = len(specimen300), specimen300.stats["bonds"]
    assert specimen300.bonds.shape == (m, 2) and (specimen300.bonds[:, 0] < specimen300.bonds[:, 1]).all()
    assert specimen300.coordination.sum() == 2 * m
    assert specimen300.stats["particles"] == n
    assert np.isclose(specimen300.coordination.mean(), specimen300.stats["bonds_per_particle"], rtol=1e-12)


def test_import_of_the_cli_export_is_exact(tmp_path, specimen300):
    specimen300.save(tmp_path / "s.h5")
    run_cli("export", tmp_path / "s.h5", "--csv", tmp_path / "p.csv", tmp_path / "b.csv", "--lammps", tmp_path / "s.data")
    from_csv = aerobpm.import_csv(tmp_path / "p.csv", tmp_path / "b.csv", config=CG300)
    from_lammps = aerobpm.import_lammps(tmp_path / "s.data", config=CG300)
    for s in (from_csv, from_lammps):
        assert same_bits(s.positions, specimen300.positions) and same_bits(s.radii, specimen300.radii)
        assert same_bits(s.bonds, specimen300.bonds) and same_bits(s.bond_lengths0, specimen300.bond_lengths0)
    run_cli("import", CG300, "--csv", tmp_path / "p.csv", tmp_path / "b.csv", "-o", tmp_path / "i.h5")
    with h5py.File(tmp_path / "i.h5") as f:
        assert same_bits(from_csv.positions, f["particles/position"][()])


def test_import_warnings_are_python_warnings(tmp_path, specimen300):
    specimen300.save(tmp_path / "s.h5")
    run_cli("export", tmp_path / "s.h5", "--csv", tmp_path / "p.csv", tmp_path / "b.csv")
    narrow = tomllib.loads(CG300.read_text())
    narrow["cylinder"]["diameter_mm"] = 6.0  # the packing sticks out of this cylinder
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        aerobpm.import_csv(tmp_path / "p.csv", tmp_path / "b.csv", config=narrow)
    assert caught and issubclass(caught[0].category, UserWarning)
