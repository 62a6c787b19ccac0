"""state_space accepted by python-control, and its frequency response equal to freq's."""

import numpy as np
import pytest

import suspension as sp

control = pytest.importorskip("control")


@pytest.mark.parametrize("law", ["optimal", "sub-optimal", "five-signal", "frequency-shaped", "passive", "skyhook"])
def test_state_space_response_equals_freq(law):
    study = sp.Study.preset("thesis-rig")
    A, B, C, D = sp.state_space(study, law)
    sys = control.ss(A, B, C, D)
    assert sys.ninputs == 1 and sys.noutputs == len(sp.OUTPUTS)
    f = np.linspace(1, 15, 57)
    resp = control.frequency_response(sys, 2 * np.pi * f)
    H = np.asarray(resp.complex).reshape(len(sp.OUTPUTS), len(f))
    fr = sp.freq(study, law, f)
    for i, (key, _unit) in enumerate(sp.OUTPUTS):
        ours = fr["response"][key]
        # Two exact routes (our complex solve of z and python-control's of w = z − g x0);
        # the loop's condition (‖A‖ ≈ 1e4, poles to 300 rad/s) allows ~1e-11.
        np.testing.assert_allclose(H[i], ours, rtol=1e-10, atol=1e-12 * np.max(np.abs(ours)), err_msg=key)
    # The closed loop is stable: python-control's poles, all Re < 0.
    assert np.all(np.real(sys.poles()) < 0)
