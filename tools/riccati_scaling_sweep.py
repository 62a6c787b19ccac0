#!/usr/bin/env python3
"""Sweep of extreme scalings through `suspension riccati` (issue 12, numerics part).

usage: riccati_sweep.py BINARY OUT.tsv

For every case: run both methods, record exit code, first line of stderr, and, on
success, the relative error of X against an independent reference: the scalar closed
form in 60-digit arithmetic (n = 1), scipy's solve_continuous_are where it gives a
finite X, and the residual of the printed X recomputed here in 60-digit arithmetic.
"""
import json
import subprocess
import sys

import mpmath
import numpy as np
import scipy.linalg

mpmath.mp.dps = 60


def exact_scalar(a, b, q, r):
    a, b, q, r = (mpmath.mpf(v) for v in (a, b, q, r))
    root = mpmath.sqrt(a * a + b * b * q / r)
    # The form without cancellation: a + root for a ≥ 0, q / (root − a)·(r/b²)·(b²/r) else.
    return r * (a + root) / (b * b) if a >= 0 else q / (root - a)


def mp_residual(A, B, Q, R, X):
    """Normwise backward error ‖R(X)‖ / (2‖A‖‖X‖ + ‖G‖‖X‖² + ‖Q‖), in 60 digits."""
    A, B, Q, R, X = (mpmath.matrix(M.tolist()) for M in (A, B, Q, R, X))
    G = B * mpmath.inverse(R) * B.T
    res = A.T * X + X * A - X * G * X + Q
    f = lambda M: mpmath.mnorm(M, "f")  # noqa: E731
    scale = 2 * f(A) * f(X) + f(G) * f(X) ** 2 + f(Q)
    return f(res) / scale if scale > 0 else f(res)


def run(binary, case, method):
    A, B, Q, R = case
    doc = json.dumps({"a": A.tolist(), "b": B.tolist(), "q": Q.tolist(), "r": R.tolist()})
    p = subprocess.run([binary, "riccati", "--input", "-", "--json", "--method", method],
                       input=doc, capture_output=True, text=True, timeout=120)
    out = None
    if p.returncode == 0:
        try:
            out = json.loads(p.stdout)
        except json.JSONDecodeError:
            out = None
    line = p.stderr.strip().splitlines()[0] if p.stderr.strip() else ""
    return p.returncode, line, out


def cases():
    one = np.array([[1.0]])
    exps = [-300, -200, -150, -100, -50, -20, 0, 20, 50, 100, 150, 200, 300]
    for which in "abqr":
        for e in exps:
            for sign in (1, -1) if which == "a" else (1,):
                v = {"a": 1.0, "b": 1.0, "q": 1.0, "r": 1.0}
                v[which] = sign * 10.0 ** e
                name = f"n=1 {which}={sign * 10.0 ** e:g}"
                yield name, tuple(np.array([[v[k]]]) for k in "abqr"), v
    # the rows
    yield "n=1 a=1e200 (issue)", (np.array([[1e200]]), one, one, one), dict(a=1e200, b=1, q=1, r=1)
    # n = 2: the double integrator, Q and R scaled, state scaled by T = diag(1, t)
    A0 = np.array([[0.0, 1.0], [0.0, 0.0]])
    B0 = np.array([[0.0], [1.0]])
    for e in [-300, -100, -20, 20, 100, 300]:
        yield f"n=2 dblint R=1e{e}", (A0, B0, np.eye(2), np.array([[10.0 ** e]])), None
        yield f"n=2 dblint Q=1e{e}I", (A0, B0, np.eye(2) * 10.0 ** e, np.array([[1.0]])), None
        yield f"n=2 dblint B=1e{e}", (A0, B0 * 10.0 ** e, np.eye(2), np.array([[1.0]])), None
        yield f"n=2 dblint time 1e{e} (A*s)", (A0 * 10.0 ** e, B0, np.eye(2), np.array([[1.0]])), None
    for e in [-100, -50, -20, 20, 50, 100]:
        t = 10.0 ** e
        T = np.diag([1.0, t])
        Ti = np.diag([1.0, 1.0 / t])
        # x' = T x: A' = T A T^-1, B' = T B, Q' = T^-T Q T^-1
        yield f"n=2 dblint state T=diag(1,1e{e})", (T @ A0 @ Ti, T @ B0, Ti @ np.eye(2) @ Ti, np.array([[1.0]])), None
    # n = 4: a seeded random stable-ish system with an unstable mode, scaled
    rng = np.random.default_rng(12)
    A4 = rng.standard_normal((4, 4))
    B4 = rng.standard_normal((4, 2))
    C4 = rng.standard_normal((4, 4))
    Q4 = C4.T @ C4 + np.eye(4)
    R4 = np.eye(2)
    for e in [-200, -50, 0, 50, 200]:
        s = 10.0 ** e
        yield f"n=4 random R*1e{e}", (A4, B4, Q4, R4 * s), None
        yield f"n=4 random Q*1e{e}", (A4, B4, Q4 * s, R4), None
        yield f"n=4 random A*1e{e}", (A4 * s, B4, Q4, R4), None


def main():
    binary, out_path = sys.argv[1], sys.argv[2]
    rows = []
    for name, case, v in cases():
        A, B, Q, R = case
        exact = None
        if v is not None:
            exact = exact_scalar(v["a"], v["b"], v["q"], v["r"])
        try:
            with np.errstate(all="ignore"):
                xs = scipy.linalg.solve_continuous_are(A, B, Q, R)
            scipy_ok = bool(np.all(np.isfinite(xs)))
        except Exception as e:  # noqa: BLE001
            xs, scipy_ok = None, False
        scipy_note = "ok" if scipy_ok else "fails"
        if scipy_ok:
            scipy_note = f"ok res={float(mp_residual(A, B, Q, R, xs)):.1e}"
        for method in ("direct", "kleinman"):
            rc, line, out = run(binary, case, method)
            detail = line
            if rc == 0 and out is not None:
                X = np.array(out["x"], dtype=float)
                parts = [f"printed res={out.get('relative_residual')}"]
                if exact is not None:
                    err = abs((mpmath.mpf(X[0, 0]) - exact) / exact) if exact != 0 else abs(mpmath.mpf(X[0, 0]))
                    parts.append(f"err vs closed form={float(err):.1e}")
                if scipy_ok:
                    d = np.linalg.norm(X - xs) / max(np.linalg.norm(xs), 1e-300)
                    parts.append(f"vs scipy={d:.1e}")
                parts.append(f"mp res={float(mp_residual(A, B, Q, R, X)):.1e}")
                detail = "; ".join(parts)
            exact_s = "" if exact is None else mpmath.nstr(exact, 6)
            rows.append((name, method, str(rc), exact_s, scipy_note, detail))
            print("\t".join(rows[-1]), flush=True)
    with open(out_path, "w") as f:
        f.write("case\tmethod\texit\texact x\tscipy\tresult\n")
        for r in rows:
            f.write("\t".join(r) + "\n")


if __name__ == "__main__":
    main()
