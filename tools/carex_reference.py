#!/usr/bin/env python3
"""Reference residuals of scipy and SLICOT SB02MD on the CAREX benchmark set.

Development tool; the Rust tests only read its output,
crates/suspension/tests/data/carex_reference.tsv.

Input: the JSON lines written by `cargo run -q -p suspension --example carex_dump`
(every example of `suspension::riccati::carex::test_set()` plus `imaginary_axis_case()`), read
from the file given with --json, or produced by running that command when --json is
absent.

For each example it solves

    A'X + XA - X B R^-1 B' X + Q = 0

with scipy.linalg.solve_continuous_are(A, B, Q, R) and with SLICOT SB02MD through
slycot (Schur method on the Hamiltonian, general scaling, stable eigenvalues first;
G = B R^-1 B'), and writes per example

  * the relative residual ||A'X + XA - X G X + Q||_F / ||X||_F (the formula of
    suspension's CareDiagnostics::relative_residual), "nan" when the solver raised;
  * whether A - G X has every eigenvalue in the open left half plane ("fail" when the
    solver raised);
  * for 4.2 and 4.3 at n = 200 only, the median wall time of repeated solves (seconds);
  * condition: the first-order relative condition estimate of the CARE (Byers 1985;
    Kenney & Hewer 1990),
        kappa = ||Omega^-1||_2 (||Q||_F + 2 ||A||_F ||X||_F + ||G||_F ||X||_F^2) / ||X||_F,
    Omega(D) = Ac' D + D Ac, Ac = A - G X, with ||Omega^-1||_2 = 1/sigma_min of its
    Kronecker matrix; X is the exact solution where the example has one, else the
    stabilising solution of smaller residual; "nan" for n > 64 or when no stabilising
    X is available;
  * scipy_error, sb02md_error: ||X - X_exact||_F / ||X_exact||_F where the example has
    a closed-form solution, else "nan".

Usage: python3 tools/carex_reference.py [--json FILE] [--out TSV] [--repeats K]
"""

import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.linalg as sla
import slycot

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_OUT = ROOT / "crates" / "suspension" / "tests" / "data" / "carex_reference.tsv"
TIMED = {("4.2", 200), ("4.3", 200)}
MAX_CONDITION_N = 64


def load_examples(json_path):
    if json_path is None:
        text = subprocess.run(
            ["cargo", "run", "-q", "-p", "suspension", "--example", "carex_dump"],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    else:
        text = Path(json_path).read_text()
    out = []
    for line in text.splitlines():
        if not line.strip():
            continue
        e = json.loads(line)
        for key in ("a", "b", "q", "r"):
            e[key] = np.array(e[key], dtype=float).reshape(
                (e["n"] if key != "r" else e["m"], e["n"] if key in ("a", "q") else e["m"])
            )
        if e["x_exact"] is not None:
            e["x_exact"] = np.array(e["x_exact"], dtype=float)
        out.append(e)
    return out


def g_matrix(b, r):
    g = b @ np.linalg.solve(r, b.T)
    return 0.5 * (g + g.T)


def relative_residual(a, g, q, x):
    res = a.T @ x + x @ a - x @ g @ x + q
    return np.linalg.norm(res, "fro") / np.linalg.norm(x, "fro")


def is_stable(a, g, x):
    return bool(np.all(np.linalg.eigvals(a - g @ x).real < 0.0))


def solve_scipy(e, g):
    return sla.solve_continuous_are(e["a"], e["b"], e["q"], e["r"])


def solve_sb02md(e, g):
    n = e["n"]
    x = slycot.sb02md(
        n, e["a"].copy(), g.copy(), e["q"].copy(), "C", hinv="D", uplo="U", scal="G", sort="S"
    )[0]
    return np.asarray(x)


def condition(a, g, q, x):
    n = a.shape[0]
    ac = a - g @ x
    eye = np.eye(n)
    omega = np.kron(eye, ac.T) + np.kron(ac.T, eye)
    smin = sla.svdvals(omega)[-1]
    if smin == 0.0:
        return float("inf")
    nx = np.linalg.norm(x, "fro")
    return (1.0 / smin) * (
        np.linalg.norm(q, "fro")
        + 2.0 * np.linalg.norm(a, "fro") * nx
        + np.linalg.norm(g, "fro") * nx * nx
    ) / nx


def run_solver(solver, e, g, repeats):
    try:
        x = solver(e, g)
    except Exception as exc:  # noqa: BLE001 - any failure is reported as "fail"
        return None, f"{type(exc).__name__}: {exc}".splitlines()[0], None
    if not np.all(np.isfinite(x)):
        return None, "non-finite X", None
    seconds = None
    if (e["id"], e["n"]) in TIMED:
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            solver(e, g)
            times.append(time.perf_counter() - t0)
        seconds = statistics.median(times)
    return x, None, seconds


def fmt(v, spec=".6e"):
    if v is None:
        return "nan"
    if isinstance(v, bool):
        return "true" if v else "false"
    return format(v, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="JSON lines from the carex_dump example")
    ap.add_argument("--out", default=str(DEFAULT_OUT))
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()

    load = os.getloadavg()[0]
    examples = load_examples(args.json)
    rows = []
    for e in examples:
        a, q = e["a"], e["q"]
        g = g_matrix(e["b"], e["r"])
        result = {}
        for name, solver in (("scipy", solve_scipy), ("sb02md", solve_sb02md)):
            x, err, seconds = run_solver(solver, e, g, args.repeats)
            if x is None:
                result[name] = dict(x=None, residual=None, stable="fail", seconds=seconds,
                                    error=None, why=err)
                continue
            xs = 0.5 * (x + x.T)
            ex = e["x_exact"]
            result[name] = dict(
                x=xs,
                residual=relative_residual(a, g, q, xs),
                stable=is_stable(a, g, xs),
                seconds=seconds,
                error=(np.linalg.norm(xs - ex, "fro") / np.linalg.norm(ex, "fro"))
                if ex is not None else None,
                why=None,
            )
        kappa = None
        if e["n"] <= MAX_CONDITION_N:
            xc = e["x_exact"]
            if xc is None or not is_stable(a, g, xc):
                cands = [r for r in result.values() if r["x"] is not None and r["stable"] is True]
                xc = min(cands, key=lambda r: r["residual"])["x"] if cands else None
            if xc is not None and is_stable(a, g, xc):
                kappa = condition(a, g, q, xc)
        p = e["parameter"]
        rows.append([
            e["id"],
            "-" if p is None else repr(float(p)),
            str(e["n"]),
            str(e["m"]),
            fmt(result["scipy"]["residual"]),
            fmt(result["sb02md"]["residual"]),
            fmt(result["scipy"]["stable"]) if result["scipy"]["stable"] != "fail" else "fail",
            fmt(result["sb02md"]["stable"]) if result["sb02md"]["stable"] != "fail" else "fail",
            "-" if result["scipy"]["seconds"] is None else fmt(result["scipy"]["seconds"], ".6f"),
            "-" if result["sb02md"]["seconds"] is None else fmt(result["sb02md"]["seconds"], ".6f"),
            fmt(kappa, ".3e"),
            fmt(result["scipy"]["error"], ".3e"),
            fmt(result["sb02md"]["error"], ".3e"),
            e["set"],
        ])
        for name in ("scipy", "sb02md"):
            if result[name]["why"]:
                print(f"{e['id']} {p} n={e['n']}: {name} failed: {result[name]['why']}",
                      file=sys.stderr)

    header = ["id", "parameter", "n", "m", "scipy_residual", "sb02md_residual",
              "scipy_stable", "sb02md_stable", "scipy_seconds", "sb02md_seconds",
              "condition", "scipy_error", "sb02md_error", "set"]
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = [
        "# CAREX reference residuals, produced by tools/carex_reference.py on " + now,
        f"# python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"slycot {slycot.__version__} (SLICOT SB02MD: dico='C', scal='G', sort='S'), "
        f"machine {platform.machine()}",
        "# input: cargo run -q -p suspension --example carex_dump (carex::test_set() and imaginary_axis_case())",
        "# residual = ||A'X + XA - X B R^-1 B' X + Q||_F / ||X||_F; nan/fail = the solver raised",
        "# stable = every eigenvalue of A - B R^-1 B' X has Re < 0",
        f"# seconds = median wall time of {args.repeats} solves, only for 4.2 and 4.3 at n = 200 "
        f"({os.cpu_count()} CPUs, load average {load:.1f} at the start of the run; "
        "indicative only on a shared machine)",
        "# condition = first-order relative condition estimate ||Omega^-1|| (||Q|| + 2||A|| ||X|| + ||G|| ||X||^2)/||X||"
        " (nan: n > 64); *_error = ||X - X_exact||_F/||X_exact||_F (nan: no closed form)",
        "\t".join(header),
    ]
    lines += ["\t".join(r) for r in rows]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out} ({len(rows)} examples)", file=sys.stderr)


if __name__ == "__main__":
    main()
