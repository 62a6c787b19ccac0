import pickle

import pytest

import suspension as sp


def test_preset_set_is_immutable_and_validated():
    base = sp.Study.preset("thesis-rig")
    s = base.set("hydraulic.spool_gain", 3e-4)
    assert s.get("hydraulic.spool_gain") == 3e-4
    assert base.get("hydraulic.spool_gain") != 3e-4  # the original is unchanged
    assert s != base and s == base.set("hydraulic.spool_gain", 3e-4)
    assert s.cli_args() == ["--preset", "thesis-rig", "--set", "hydraulic.spool_gain=0.0003"]
    assert sp.Study.preset("thesis-rig").set("hydraulic.supply", "accumulator").get(
        "hydraulic.supply"
    ) == "accumulator"


def test_keys_are_the_cli_list(cli):
    listed = [line.split()[0] for line in cli("config", "--list").splitlines() if "." in line.split(" ")[0]]
    assert sp.Study.keys() == listed
    d = sp.Study.preset("thesis-rig").to_dict()
    assert list(d) == listed


def test_parameter_error_carries_key_value_unit():
    with pytest.raises(sp.ParameterError) as e:
        sp.Study.preset("thesis-rig").set("vehicle.body_mass", -1.0)
    err = e.value
    assert (err.key, err.value, err.unit) == ("vehicle.body_mass", -1.0, "kg")
    assert "> 0" in err.accepted
    assert isinstance(err, sp.SuspensionError) and isinstance(err, ValueError)


def test_config_errors():
    with pytest.raises(sp.ConfigError, match="did you mean"):
        sp.Study.preset("thesis-rig").set("vehicle.bodymass", 1.0)
    with pytest.raises(sp.ConfigError, match="unknown preset"):
        sp.Study.preset("thesis-rg")
    with pytest.raises(sp.ConfigError):
        sp.Study.preset("thesis-rig").set("hydraulic.supply", "nitrogen")
    with pytest.raises(TypeError):
        sp.Study.preset("thesis-rig").set("vehicle.body_mass", True)


def test_from_toml_text_and_path(tmp_path):
    text = "[vehicle]\nbody_mass = 80.5\n"
    s = sp.Study.from_toml(text)
    assert s.get("vehicle.body_mass") == 80.5
    f = tmp_path / "my.toml"
    f.write_text(text)
    assert sp.Study.from_toml(f) == s and sp.Study.from_toml(str(f)) == s
    with pytest.raises(sp.ParameterError) as e:
        sp.Study.from_toml("[vehicle]\nbody_mass = -3\n")
    assert e.value.key == "vehicle.body_mass"
    # The whole study round-trips through its TOML.
    assert sp.Study.from_toml(s.to_toml()) == s


def test_pickle_round_trips_bit_for_bit():
    s = sp.Study.preset("thesis-rig").set("vehicle.body_mass", 0.1 + 0.2)
    t = pickle.loads(pickle.dumps(s))
    assert t == s and t.get("vehicle.body_mass") == 0.1 + 0.2
    err = pickle.loads(pickle.dumps(sp.ParameterError("m", key="k", value=1.0, unit="kg", accepted="x")))
    assert (err.key, err.unit) == ("k", "kg")


def test_version():
    assert sp.__version__ == "0.1.0"
