"""``sp.design``'s result: a read-only Mapping, built key by key when read, equal to the
whole document (the CLI comparison is test_cli_parity's)."""

import pickle
from collections.abc import Mapping

import numpy as np
import pytest

import suspension as sp

STUDY = sp.Study.preset("thesis-rig").set("weights.r", 2e-10)


def test_design_is_a_mapping_of_the_document(cli):
    import json

    doc = json.loads(cli("design", "--json", *STUDY.cli_args()))
    laws = sp.design(STUDY)
    assert isinstance(laws, Mapping)
    assert list(laws) == sorted(doc) + ["gain_labels"] and len(laws) == len(doc) + 1
    assert "lqr" in laws and "nope" not in laws
    with pytest.raises(KeyError):
        laws["nope"]
    assert laws.get("nope") is None
    # Converted once: a second read is the same object.
    assert laws["lqr"] is laws["lqr"]
    whole = dict(laws)
    assert set(whole) == set(laws) and whole["lqr"] is laws["lqr"]
    assert laws.to_dict().keys() == whole.keys()
    np.testing.assert_array_equal(whole["lqr"]["k"], [float(x) for x in doc["lqr"]["k"]])
    assert whole["configuration"]["set"] == doc["configuration"]["set"] == [STUDY.cli_args()[3]]
    from test_cli_parity import same

    same(doc, whole)


def test_design_pickles_as_its_dict():
    laws = sp.design(STUDY)
    back = pickle.loads(pickle.dumps(laws))
    assert type(back) is dict and list(back) == list(laws)
    np.testing.assert_array_equal(back["frequency_shaped"]["k"], laws["frequency_shaped"]["k"])


def test_design_of_a_whole_vehicle_is_the_command_document():
    laws = sp.design(sp.Study.preset("passenger-car"))
    assert isinstance(laws, sp.Design) and "gain_labels" in laws and "model" in laws


def test_design_overhead_is_measured_against_the_same_rust_work():
    # The computation inside design() is summed by the extension; the Python call costs
    # that plus the binding. Only a sanity bound here (the figure is python/bench.py's):
    # the binding's share is below the computation's on any machine.
    from suspension import _core

    _core._design_compute_seconds()
    import time

    t0 = time.perf_counter()
    for _ in range(20):
        sp.design(STUDY)
    total = time.perf_counter() - t0
    inner = _core._design_compute_seconds()
    assert 0 < inner <= total
    assert total - inner < inner, (total, inner)


def identical(a, b, where="doc"):
    """The same structure, types, dtypes, shapes and values."""
    assert type(a) is type(b), (where, type(a), type(b))
    if isinstance(a, dict):
        assert list(a) == list(b), where
        for k in a:
            identical(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            identical(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, where
        np.testing.assert_array_equal(a, b, err_msg=where)
    else:
        assert a == b, where


def test_rust_arrays_follow_the_python_rules():
    # The document's arrays are made in Rust (sections of a Design); the other commands'
    # by suspension._arrays: both give the same objects of the same JSON.
    from suspension import _arrays, _core

    handle = _core.design(STUDY)
    for key in handle.keys():
        identical(_arrays(handle.section(key, arrays=False)), handle.section(key), key)
    assert sp.design(STUDY)["lqr"]["poles"].dtype == complex
