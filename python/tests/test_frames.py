import numpy as np
import pytest

import suspension as sp

pd = pytest.importorskip("pandas")


def test_freq_to_frame():
    fr = sp.freq(None, "passive", np.linspace(1, 15, 5))
    df = fr.to_frame()
    assert list(df["freq_hz"]) == list(fr["freq_hz"]) and "body_db" in df
    assert df["force_db"].isna().all()  # the passive law's actuator force is zero: no dB


def test_rows_to_frame():
    rows = sp.batch(None, vary={"vehicle.body_mass": [70.0, 75.0]}, points=3)
    df = rows.to_frame()
    assert len(df) == 6 and set(df["vehicle.body_mass"]) == {70.0, 75.0}
    assert df.loc[(df["index"] == 1) & (df["freq_hz"] == 15.0), "body_db"].item() == rows[1]["outputs"]["body_db"][2]
    step = sp.batch(None, vary={"vehicle.body_mass": [70.0]}, job="step").to_frame()
    assert len(step) == len(sp.OUTPUTS)
