"""care against scipy.linalg.solve_continuous_are (CAREX examples 1.1–1.3 and seeded
random problems, with and without e and s)."""

import numpy as np
import pytest
import scipy.linalg as sl

import suspension as sp

CAREX = {
    # Abels & Benner, CAREX (1999), examples 1.1, 1.2, 1.3 (SLICOT BB01AD).
    "1.1": ([[0, 1], [0, 0]], [[0], [1]], [[1, 0], [0, 2]], [[1]]),
    "1.2": ([[4, 3], [-4.5, -3.5]], [[1], [-1]], [[9, 6], [6, 4]], [[1]]),
    "1.3": (
        [[0, 1, 0, 0], [0, -1.89, 0.39, -5.53], [0, -0.034, -2.98, 2.43], [0.034, -0.0011, -0.99, -0.21]],
        [[0, 0], [0.36, -1.6], [-0.95, -0.032], [0.03, 0]],
        [[2.313, 2.727, 0.688, 0.023], [2.727, 4.271, 1.148, 0.323], [0.688, 1.148, 0.313, 0.102],
         [0.023, 0.323, 0.102, 0.083]],
        [[1, 0], [0, 1]],
    ),
}


def e_of(n):
    i, j = np.indices((n, n))
    return np.eye(n) + 0.1 * (((i + 2 * j) % 5) - 2) / n


def s_of(n, m):
    i, j = np.indices((n, m))
    return 0.1 * (((i + j) % 3) - 1)


def residual(a, b, q, r, e, s, x):
    g = e.T @ x @ b + s
    res = a.T @ x @ e + e.T @ x @ a - g @ np.linalg.solve(r, g.T) + q
    return np.linalg.norm(res) / np.linalg.norm(x)


def problems():
    for name, (a, b, q, r) in CAREX.items():
        yield name, *(np.array(m, dtype=float) for m in (a, b, q, r))
    rng = np.random.default_rng(16)
    for k in range(6):
        n, m = 3 + k, 1 + k % 3
        # A − 2I keeps these CAREs well conditioned (‖X‖_F ≤ 30 for seed 16, checked
        # below), the premise of the 1e-11 agreement; seed 15 draws one with ‖X‖ = 3e5
        # (B nearly unable to reach a mode), where the two solvers agree to 4e-11 only.
        a = rng.standard_normal((n, n)) - 2 * np.eye(n)
        b = rng.standard_normal((n, m))
        c = rng.standard_normal((n, n))
        q = c @ c.T + np.eye(n)
        d = rng.standard_normal((m, m))
        r = d @ d.T + np.eye(m)
        yield f"random{k}", a, b, q, r


@pytest.mark.parametrize("mode", ["", "e", "s", "es"])
def test_care_equals_scipy(mode):
    for name, a, b, q, r in problems():
        n, m = b.shape
        e = e_of(n) if "e" in mode else None
        s = s_of(n, m) if "s" in mode else None
        X, K, info = sp.care(a, b, q, r, e=e, s=s)
        assert np.linalg.norm(X) < 1e3, name  # the well-conditioned premise
        # scipy 1.17's pencil balancing returns a wrong X for a nonsymmetric E (residual
        # 0.1 on CAREX 1.3), so the reference with E is its unbalanced solution.
        Xs = sl.solve_continuous_are(a, b, q, r, e=e, s=s, balanced=e is None)
        E = np.eye(n) if e is None else e
        S = np.zeros((n, m)) if s is None else s
        # Both backward stable on well-conditioned problems: agreement to 1e-11 relative
        # leaves room for the condition numbers of these (κ ≲ 1e3) problems.
        assert np.linalg.norm(X - Xs) <= 1e-11 * np.linalg.norm(Xs), name
        assert residual(a, b, q, r, E, S, X) < 1e-13, name
        assert info["relative_residual"] < 1e-13
        np.testing.assert_allclose(K, np.linalg.solve(r, b.T @ X @ E + S.T), rtol=1e-12, atol=1e-12)
        poles = sl.eigvals(a - b @ K, E)
        assert np.all(poles.real < 0), name
        ours = info["closed_loop_poles"]
        # Each generalised eigenvalue of (A − BK, E) is one of ours (nearest match).
        for p in poles:
            assert np.min(np.abs(ours - p)) <= 1e-9 * abs(p), (name, p)
        assert (info["descriptor_condition"] is None) == (e is None)


def test_care_errors():
    a, b, q, r = (np.array(m, dtype=float) for m in CAREX["1.1"])
    with pytest.raises(sp.CareError) as e:
        sp.care(a, b, q, r, e=[[1, 2], [2, 4]])
    assert e.value.reason == "singular_descriptor"
    with pytest.raises(sp.CareError) as e:
        sp.care(a, b, q, -r)
    assert e.value.reason == "r_not_positive_definite"
    with pytest.raises(sp.CareError) as e:
        sp.care(a, b[:1], q, r)
    assert e.value.reason == "dimension_mismatch"
    with pytest.raises(sp.CareError) as e:
        sp.care([[1.0, 0], [0, 1]], [[1.0], [0]], q, r)  # the mode at +1 of x2 is uncontrollable
    assert e.value.reason == "not_stabilisable"
    X, _, _ = sp.care(a, b, q, r)
    np.testing.assert_allclose(X, [[2, 1], [1, 2]], rtol=1e-15)  # CAREX 1.1's exact solution
    assert sp.riccati(a, b, q, r)["x"].shape == (2, 2)
