"""Every error is a subclass of aerobpm.Error with the command line's message; a dict config is checked by the
same declarations as a TOML file and gives the same message, with <dict> for the file and no line."""
import pytest

import aerobpm
from conftest import CG300, cli_error


def test_hierarchy():
    for name in ("ConfigError", "InputFileError", "SimulationError", "ArgumentError"):
        cls = getattr(aerobpm, name)
        assert issubclass(cls, aerobpm.Error) and cls.__module__ == "aerobpm"
    assert issubclass(aerobpm.ArgumentError, ValueError)


def test_unknown_key_in_a_file_has_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(CG300.read_text().replace("[particles]\n", "[particles]\nradius_mm = 1.0\n"))
    expected = cli_error("generate", bad, "-o", tmp_path / "s.h5")
    assert expected == f"{bad}: [particles] radius_mm (line 13): unknown key. Did you mean 'radius_um'? (See --help for the known keys.)"
    with pytest.raises(aerobpm.ConfigError) as e:
        aerobpm.generate(bad)
    assert str(e.value) == expected


def test_dict_and_file_give_the_same_message_but_for_file_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[specimen]\nconfig = 'x.toml'\n[compression]\nmax_strain = 2.0\n")
    with pytest.raises(aerobpm.ConfigError) as from_file:
        aerobpm.Compression(bad)
    with pytest.raises(aerobpm.ConfigError) as from_dict:
        aerobpm.Compression({"compression": {"max_strain": 2.0}})
    tail = ": value 2 is outside the valid range [0.0001, 0.95]"
    assert str(from_file.value).startswith(f"{bad}: [compression] max_strain (line 4)" + tail)
    assert str(from_dict.value).startswith("<dict>: [compression] max_strain" + tail)
    assert str(from_file.value).split(tail)[1] == str(from_dict.value).split(tail)[1]


def test_dict_type_errors():
    with pytest.raises(aerobpm.ConfigError, match=r"^<dict>: \[compression\] max_strain: expected a number, found a string$"):
        aerobpm.Compression({"compression": {"max_strain": "0.1"}})
    with pytest.raises(aerobpm.ConfigError, match=r"^<dict>: \[compression\] max_strain: a Python set is not a TOML value"):
        aerobpm.Compression({"compression": {"max_strain": {0.1}}})
    with pytest.raises(aerobpm.ConfigError, match=r"^<dict>: \[model\] colour: unknown key"):
        aerobpm.Model({"model": {"colour": "red"}})


def test_input_file_error_names_file_and_line(tmp_path):
    particles = tmp_path / "p.csv"
    particles.write_text("id,x,y,z,radius\n1,0,0,0,1e-4\n2,0,0,zero,1e-4\n")
    expected = cli_error("import", CG300, "--csv", particles, "-o", tmp_path / "s.h5")
    assert expected.startswith(f"{particles}:3: ")
    with pytest.raises(aerobpm.InputFileError) as e:
        aerobpm.import_csv(particles, config=CG300)
    assert str(e.value) == expected
    with pytest.raises(aerobpm.InputFileError, match="no such file"):
        aerobpm.load_specimen(tmp_path / "missing.h5")
    with pytest.raises(aerobpm.InputFileError, match=r"cannot open the curve file"):
        aerobpm.read_curve(tmp_path / "missing.csv")


def test_argument_errors(specimen300):
    with pytest.raises(aerobpm.ArgumentError, match=r"^seed: '-1' is not an integer in the valid range"):
        aerobpm.generate(CG300, seed=-1)
    with pytest.raises(aerobpm.ArgumentError, match=r"^length_unit: 0 is outside the valid range"):
        aerobpm.import_csv("p.csv", config=CG300, length_unit=0.0)
    with pytest.raises(aerobpm.ArgumentError, match=r"'gamma' is no parameter of the bond law aerogel"):
        aerobpm.Model().with_params({"gamma": 1.0})


def test_unstable_run_is_a_simulation_error(specimen300):
    # A time step far above the stable one: the run blows up and the kernel names the step.
    model = aerobpm.Model({"solver": {"time_step_safety": 10.0}})
    with pytest.raises(aerobpm.SimulationError) as e:
        aerobpm.compress(specimen300, model, {"compression": {"max_strain": 0.05, "punch_speed_mm_s": 500.0}})
    assert str(e.value).startswith("unstable run at step ") and "Lower solver.time_step_safety" in str(e.value)


def test_a_dict_config_that_writes_files_needs_a_folder():
    with pytest.raises(aerobpm.ArgumentError, match=r"^output: a config given as a dict needs output= or \[output\] directory$"):
        aerobpm.calibrate({"calibration": {}})
