"""The package's results against the CLI's JSON, number for number (same code, same
study: the Study's cli_args give the binary the same doubles)."""

import json

import numpy as np
import pytest

import suspension as sp

STUDY = sp.Study.preset("thesis-rig").set("hydraulic.spool_gain", 3e-4).set("vehicle.body_mass", 0.1 + 72.2)


def same(doc, ours):
    """Every JSON value equal to ours, arrays entry by entry (exact)."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            if k == "poles" and isinstance(ours[k], np.ndarray):
                np.testing.assert_array_equal(ours[k], [complex(p["re"], p["im"]) for p in v])
                same(v, ours["pole_details"])
            else:
                same(v, ours[k])
    elif isinstance(doc, list) and isinstance(ours, np.ndarray):
        np.testing.assert_array_equal(ours, np.array(doc, dtype=float))
    elif isinstance(doc, list):
        assert len(doc) == len(ours)
        for a, b in zip(doc, ours):
            same(a, b)
    else:
        assert doc == ours, (doc, ours)


def test_design_equals_cli_json(cli):
    doc = json.loads(cli("design", "--json", *STUDY.cli_args()))
    laws = sp.design(STUDY)
    same(doc, laws)
    assert laws["lqr"]["k"].shape == (4,)
    assert [l["signal"] for l in laws["gain_labels"]["lqr.k"]] == ["x1 − x0", "x2 − x0", "x3", "x4"]
    assert laws["lqr"]["poles"].dtype == complex


@pytest.mark.parametrize("law", ["optimal", "sub-optimal", "frequency-shaped", "passive"])
def test_freq_equals_cli_json(cli, law):
    doc = json.loads(cli("freq", "--json", "--points", "57", "--controller", law, *STUDY.cli_args()))
    f = [p["freq_hz"] for p in doc["points"]]
    np.testing.assert_allclose(f, np.linspace(1, 15, 57), rtol=0, atol=1e-14)
    fr = sp.freq(STUDY, law, f)
    for col in doc["points"][0]:
        np.testing.assert_array_equal(fr[col], [p[col] for p in doc["points"]], err_msg=col)


def test_freq_hydraulic_equals_cli_json(cli):
    doc = json.loads(
        cli("freq", "--json", "--actuator", "hydraulic", "--points", "3", "--threads", "2", *STUDY.cli_args())
    )
    f = [p["freq_hz"] for p in doc["points"]]
    fr = sp.freq(STUDY, "sub-optimal", f, actuator="hydraulic")
    for col in ["body_db", "axle_db", "ideal_body_db", "ideal_axle_db", "peak_spool_m", "periods"]:
        np.testing.assert_array_equal(fr[col], [p[col] for p in doc["points"]], err_msg=col)
    assert fr["integrator"] == [p["integrator"] for p in doc["points"]]


def test_step_equals_cli_json(cli):
    doc = json.loads(cli("step", "--json", "--controller", "optimal", *STUDY.cli_args()))
    same(doc, sp.step(STUDY, "optimal"))


def test_batch_rows_equal_cli_lines(cli):
    vary = {"vehicle.body_mass": sp.normal(72.3, 5), "hydraulic.spool_gain": sp.uniform(2e-4, 4e-4)}
    args = ["batch", *STUDY.cli_args(), "--vary", "vehicle.body_mass=normal(72.3,5)",
            "--vary", "hydraulic.spool_gain=uniform(0.0002,0.0004)", "--n", "40", "--seed", "7"]
    lines = [json.loads(l) for l in cli(*args).splitlines()]
    rows = sp.batch(STUDY, vary=vary, n=40, seed=7)
    assert rows == lines
    # A shard is its slice of the whole, whatever the thread count.
    part = sp.batch(STUDY, vary=vary, n=40, seed=7, shard=(3, 8), threads=1)
    assert part == lines[15:20]
    grid = sp.batch(STUDY, vary={"vehicle.body_mass": [70.0, 71.5], "vehicle.axle_mass": sp.grid(11, 13, 3)},
                    job="step")
    assert [r["index"] for r in grid] == list(range(6))
    assert grid[4]["inputs"] == {"vehicle.body_mass": 71.5, "vehicle.axle_mass": 12.0}


def test_batch_refused_value_is_a_row():
    rows = sp.batch(None, vary={"vehicle.body_mass": [-1.0, 72.3]})
    assert rows[0]["outputs"] is None and "vehicle.body_mass" in rows[0]["error"]
    assert rows[1]["error"] is None


def test_other_commands_run():
    assert "controllers" in sp.compare(STUDY) or sp.compare(STUDY)
    assert sp.force_loop(STUDY)
    assert sp.size_valve(STUDY)


def test_errors_from_commands():
    with pytest.raises(sp.ConfigError):
        sp.freq(STUDY, "optimum", [1.0])
    with pytest.raises(sp.AnalysisError, match="frequency"):
        sp.freq(STUDY, "optimal", [0.0, 1.0])
    with pytest.raises(sp.AnalysisError):
        sp.state_space(STUDY, "semi-active-skyhook")
    with pytest.raises(sp.BudgetError) as e:
        sp.freq(STUDY, "sub-optimal", np.linspace(0.001, 0.002, 200), actuator="hydraulic")
    assert e.value.raisable in (True, False) and e.value.limit > 0


def test_simulate_sweep_road_equal_cli_json(cli):
    same(json.loads(cli("simulate", "--json", *STUDY.cli_args())), sp.simulate(STUDY))
    doc = json.loads(cli("sweep", "--json", *STUDY.cli_args(), "--vary", "hydraulic.spool_gain=0.0002,0.0003",
                         "--points", "2"))
    same(doc, sp.sweep(STUDY, {"hydraulic.spool_gain": [2e-4, 3e-4]}, points=2))
    same(json.loads(cli("road", "--json", "--duration", "2.0")), sp.road(duration=2.0))
