#!/usr/bin/env python3
"""Python peer of the toolkit's nonlinear hydraulic frequency sweep, timed on this machine.

Development tool only (needs numpy and scipy; numba is optional and enables the RK4
case); the toolkit and its tests never run it. Usage:

    python3 tools/peer_hydraulic.py            # full run, about 1 to 2 minutes
    python3 tools/peer_hydraulic.py --quick    # one timing run per case instead of 3

and, to print the differences from the toolkit's own sweep (same model, same values):

    cargo run -q --release -- freq --actuator hydraulic --controller sub-optimal \
        --from 1 --to 15 --points 15 --json > /tmp/tk_3e9.json
    cargo run -q --release -- freq --actuator hydraulic --controller sub-optimal \
        --from 1 --to 15 --points 15 --json --set hydraulic.flow_coefficient=1.5e-3 \
        > /tmp/tk_150e9.json
    python3 tools/peer_hydraulic.py --toolkit /tmp/tk_3e9.json /tmp/tk_150e9.json

What it computes: the 8-state rig model of docs/model.md sections 2.1-2.4 (thesis Figure 4.1 a),
written to reproduce `HydraulicModel::derivative` of crates/suspension/src/hydraulic/
model.rs with every option off (the preset `thesis-rig`), and its sinusoidal steady state
at 1, 2, ..., 15 Hz with the sub-optimal law:

    y = [Py, Pz, x1, x2, x3, x4, Vlpd, Vlpout],  dy = x1 - x2,  v = x4 - x3
    Fa = Py Ay - Pz Az,  x4' = (Fa + ks dy)/M2,  x3' = (lam (x0 - x1) - Fa - ks dy)/M1
    Fd = kd x3 + (kv - kd) x4 + ka x4' + (Klpfilter/Klc) Vlpout   (x4' from this state)
    Verr = Klc (Fd - Fa),  Xsp = clamp(Kf Verr, -1e-3, 1e-3)
    Xsp >= 0: Qy = Csp Xsp S(Ps - Py), Qz = Csp Xsp S(Pz - Pe)     S = sign(.) sqrt|.|
    Xsp <  0: Qy = Csp Xsp S(Py - Pe), Qz = Csp Xsp S(Ps - Pz)
    Py' = beta (Qy - Ay v)/(Vy0 - Ay dy),  Pz' = beta (Az v - Qz)/(Vz0 + Az dy)   (Cp = 0)
    Vlpd' = Klp x2 - a1 Vlpd - a2 Vlpout,  Vlpout' = Vlpd,  x0 = X0 sin(2 pi f t)

Values: the toolkit's own design for the rig (`suspension design --json`, sub_optimal):
M1 = 11.9 kg, M2 = 72.3 kg, lam = 31 500 N/m (the design value, not the 31 450 of the
thesis's simulation constants), ks = 17 480 N/m, ka = -54.0804 kg,
kd = 877.1575549473024 N s/m, kv - kd = -2436.350449116614 N s/m (kv = -1559.19289...);
the other constants are docs/model.md section 2.3 (Kf = 1e-4 m/V, Xmax = 1 mm, X0 = 4.1 mm).
Two servo gains: Csp = 3e-5 (Csp Kf = 3e-9, the rig) and Csp = 1.5e-3 (150e-9).

Steady state (a SIMPLER criterion than the toolkit's, on purpose): start from the
thesis's zero state with Py = Pz = 4.915e6 Pa at t = 0 (the toolkit starts from the
linearised model's periodic solution, so it needs fewer periods), integrate period by
period, and in each period [kT, (k+1)T] take the peak-to-peak of x1 and x2; stop when
|20 log10(pp_k / pp_{k-1})| < 1e-4 dB for both, in two consecutive periods, and report
the last period: 20 log10(pp / (2 X0)) dB (thesis eq 5.1). The toolkit additionally
bounds the change still to come from the geometric decay of the changes, so it can run
longer on slowly decaying transients. Peak-to-peak comes from dense samples (LSODA: 256
per period from its dense output; RK4: every step), refined where the velocity (x3 or x4,
the derivative of x1 or x2) changes sign between two samples by the cubic Hermite
interpolant through their values and derivatives (the raw 256-sample maximum would be
biased low by up to about 1e-3 dB).

Integrators timed (wall clock, time.perf_counter, median of 3 sweeps of 15 points):
 (a) scipy.integrate.LSODA, rtol = 1e-8, atol = 1e-2 Pa (pressures), 1e-11 m
     (displacements), 1e-10 m/s (velocities), 1e-12 (filter states), right-hand side in
     plain Python (scalar math on y.tolist()), finite-difference Jacobian (the default).
     One solver object per frequency is stepped from t = 0 without restarts and sampled
     through its dense output, which is what solve_ivp(t_eval=...) does inside, but
     stopping as soon as the criterion holds (a period-by-period solve_ivp restarts
     LSODA's order and step-size history every period, which is slower).
 (b) with numba: the same model and criterion in one jitted function, fixed-step RK4 at
     h = 0.86 ms (3e-9) and 14 us (150e-9), half the linearised RK4 stability limits
     1.72 ms and 28 us, shortened to T/ceil(T/h) so that each period ends on a step.
     The JIT compile is excluded by a warm-up call (its time is printed).
 (c) with numba: LSODA as in (a) with the numba-jitted right-hand side, to separate the
     cost of the Python right-hand side from that of the solver.
If the full LSODA sweep at 150e-9 would take too long for the budget, fewer
frequencies are timed and the sweep time is extrapolated (the output says so).
"""
import argparse
import json
import math
import platform
import statistics
import sys
import time

import numpy as np
import scipy
from scipy.integrate import LSODA

try:
    import numba
    from numba import njit
except ImportError:  # numba is optional
    numba = None

# ---------------------------------------------------------------- constants (SI)
M1, M2 = 11.9, 72.3                 # axle, body mass (kg)
LAM, KS = 31500.0, 17480.0          # tyre (design value), body spring (N/m)
KA = -54.0804                       # body_acceleration_gain (kg)
KD = 877.1575549473024              # axle_velocity_gain (N s/m)
KV_MINUS_KD = -2436.350449116614    # body_velocity_gain = kv - kd (N s/m)
KV = -1559.1928941693118            # kv (N s/m), for the record
BETA = 1500e6                       # bulk modulus (Pa)
PS, PE = 9.93e6, 0.1e6              # supply, return (Pa)
P0 = 4.915e6                        # initial chamber pressures (Pa)
KF, XMAX = 1.0e-4, 1.0e-3           # spool gain (m/V), spool limit (m)
AY = AZ = 0.285e-3                  # piston areas (m^2)
VY0 = VZ0 = 0.05e-3                 # chamber volumes at dy = 0 (m^3)
KLC, KLP = 0.01, 0.1932             # load cell (V/N), position transducer (V/m)
KLPF, A1, A2 = 2.1, 20.0, 10.0      # position filter gain and coefficients
X0 = 0.0041                         # road amplitude (m)
CASES = [("Csp*Kf = 3e-9 (Csp = 3e-5)", 3e-5, 0.86e-3),
         ("Csp*Kf = 150e-9 (Csp = 1.5e-3)", 1.5e-3, 14e-6)]
FREQS = [float(f) for f in range(1, 16)]
TOL_DB = 1e-4
SAMPLES = 256
MAX_PERIODS = 5000
ATOL = np.array([1e-2, 1e-2, 1e-11, 1e-11, 1e-10, 1e-10, 1e-12, 1e-12])
RTOL = 1e-8
FIRST_STEP = 1e-6
POS = KLPF / KLC


def y_start():
    y = np.zeros(8)
    y[0] = y[1] = P0
    return y


def make_rhs(csp, omega):
    """Plain-Python right-hand side for one servo gain and road frequency."""
    def rhs(t, y):
        py, pz, x1, x2, x3, x4, vlpd, vlpout = y.tolist()
        x0 = X0 * math.sin(omega * t)
        dy = x1 - x2
        v = x4 - x3
        fa = py * AY - pz * AZ
        spring = KS * dy
        x4dot = (fa + spring) / M2
        x3dot = (LAM * (x0 - x1) - fa - spring) / M1
        fd = KD * x3 + KV_MINUS_KD * x4 + KA * x4dot + POS * vlpout
        xsp = KF * (KLC * (fd - fa))
        if xsp > XMAX:
            xsp = XMAX
        elif xsp < -XMAX:
            xsp = -XMAX
        if xsp >= 0.0:
            d1, d2 = PS - py, pz - PE
        else:
            d1, d2 = py - PE, PS - pz
        s1 = math.sqrt(d1) if d1 >= 0.0 else -math.sqrt(-d1)
        s2 = math.sqrt(d2) if d2 >= 0.0 else -math.sqrt(-d2)
        qy = csp * xsp * s1
        qz = csp * xsp * s2
        return [BETA * (qy - AY * v) / (VY0 - AY * dy),
                BETA * (AZ * v - qz) / (VZ0 + AZ * dy),
                x3, x4, x3dot, x4dot,
                KLP * x2 - A1 * vlpd - A2 * vlpout, vlpd]
    return rhs


def hermite_pp(x, v, dt):
    """Peak-to-peak of samples x (step dt, derivative samples v), with each extremum
    refined by the cubic Hermite interpolant where v changes sign."""
    hi, lo = float(x.max()), float(x.min())
    idx = np.nonzero(v[:-1] * v[1:] < 0.0)[0].tolist()
    xs, vs = x.tolist(), v.tolist()
    for i in idx:
        e = _hermite_extremum(xs[i], xs[i + 1], vs[i] * dt, vs[i + 1] * dt)
        hi = max(hi, e)
        lo = min(lo, e)
    return hi - lo


def _hermite_extremum(p0, p1, m0, m1):
    """Value at the stationary point in (0, 1) of the cubic Hermite p(s) with p(0) = p0,
    p(1) = p1, p'(0) = m0, p'(1) = m1 (m0 m1 < 0); p0 if none is found."""
    # p'(s) = a s^2 + b s + c
    a = 6.0 * p0 + 3.0 * m0 - 6.0 * p1 + 3.0 * m1
    b = -6.0 * p0 - 4.0 * m0 + 6.0 * p1 - 2.0 * m1
    c = m0
    if a == 0.0:
        s = -c / b if b != 0.0 else 0.0
    else:
        disc = b * b - 4.0 * a * c
        disc = math.sqrt(disc) if disc > 0.0 else 0.0
        q = -0.5 * (b + math.copysign(disc, b))
        r1 = q / a
        r2 = c / q if q != 0.0 else r1
        s = r1 if 0.0 <= r1 <= 1.0 else r2
    if not 0.0 <= s <= 1.0:
        return p0
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1


def db(pp):
    return 20.0 * math.log10(pp / (2.0 * X0))


def lsoda_point(f, rhs):
    """Steady state at f Hz with LSODA: (body dB, axle dB, periods, nfev)."""
    period = 1.0 / f
    # first_step: left to LSODA, the first step is sized against t_bound (thousands of
    # periods) and steps over the whole first period from the resting state, missing the
    # forcing there (harmless for the result, but it wastes a period).
    solver = LSODA(rhs, 0.0, y_start(), MAX_PERIODS * period, rtol=RTOL, atol=ATOL,
                   first_step=FIRST_STEP)
    grid = np.arange(SAMPLES + 1) / SAMPLES   # fractions of a period, both ends
    dt = period / SAMPLES
    prev, ok, k = None, 0, 0
    buf = np.empty((8, SAMPLES + 1))
    buf[:, 0] = y_start()
    filled = 1
    times = k * period + grid * period
    while True:
        while solver.t < times[-1]:
            solver.step()
            if solver.status == "failed":
                raise RuntimeError(f"LSODA failed at {f} Hz, t = {solver.t}")
            # Samples in (t_old, t]; the first sample of a period is the last one of the
            # previous period (copied below).
            j = filled
            while j <= SAMPLES and times[j] <= solver.t:
                j += 1
            if j > filled:
                buf[:, filled:j] = solver.dense_output()(times[filled:j])
                filled = j
        pp1 = hermite_pp(buf[2], buf[4], dt)
        pp2 = hermite_pp(buf[3], buf[5], dt)
        k += 1
        if prev is not None:
            d1 = abs(20.0 * math.log10(pp1 / prev[0]))
            d2 = abs(20.0 * math.log10(pp2 / prev[1]))
            ok = ok + 1 if (d1 < TOL_DB and d2 < TOL_DB) else 0
            if ok == 2:
                return db(pp2), db(pp1), k, solver.nfev
        if k >= MAX_PERIODS:
            raise RuntimeError(f"not periodic after {k} periods at {f} Hz")
        prev = (pp1, pp2)
        buf[:, 0] = buf[:, SAMPLES]
        filled = 1
        times = k * period + grid * period


def lsoda_sweep(csp, freqs, make=make_rhs):
    return [lsoda_point(f, make(csp, 2.0 * math.pi * f)) for f in freqs]


# ------------------------------------------------------------------- numba part
if numba is not None:
    @njit(cache=False, fastmath=False)
    def nb_rhs(t, y, out, csp, omega):
        py, pz, x1, x2 = y[0], y[1], y[2], y[3]
        x3, x4, vlpd, vlpout = y[4], y[5], y[6], y[7]
        x0 = X0 * math.sin(omega * t)
        dy = x1 - x2
        v = x4 - x3
        fa = py * AY - pz * AZ
        spring = KS * dy
        x4dot = (fa + spring) / M2
        x3dot = (LAM * (x0 - x1) - fa - spring) / M1
        fd = KD * x3 + KV_MINUS_KD * x4 + KA * x4dot + POS * vlpout
        xsp = KF * (KLC * (fd - fa))
        if xsp > XMAX:
            xsp = XMAX
        elif xsp < -XMAX:
            xsp = -XMAX
        if xsp >= 0.0:
            d1 = PS - py
            d2 = pz - PE
        else:
            d1 = py - PE
            d2 = PS - pz
        s1 = math.sqrt(d1) if d1 >= 0.0 else -math.sqrt(-d1)
        s2 = math.sqrt(d2) if d2 >= 0.0 else -math.sqrt(-d2)
        qy = csp * xsp * s1
        qz = csp * xsp * s2
        out[0] = BETA * (qy - AY * v) / (VY0 - AY * dy)
        out[1] = BETA * (AZ * v - qz) / (VZ0 + AZ * dy)
        out[2] = x3
        out[3] = x4
        out[4] = x3dot
        out[5] = x4dot
        out[6] = KLP * x2 - A1 * vlpd - A2 * vlpout
        out[7] = vlpd

    @njit(cache=False)
    def nb_hermite_extremum(p0, p1, m0, m1):
        a = 6.0 * p0 + 3.0 * m0 - 6.0 * p1 + 3.0 * m1
        b = -6.0 * p0 - 4.0 * m0 + 6.0 * p1 - 2.0 * m1
        c = m0
        if a == 0.0:
            s = -c / b if b != 0.0 else 0.0
        else:
            disc = b * b - 4.0 * a * c
            disc = math.sqrt(disc) if disc > 0.0 else 0.0
            q = -0.5 * (b + math.copysign(disc, b))
            r1 = q / a
            r2 = c / q if q != 0.0 else r1
            s = r1 if (r1 >= 0.0 and r1 <= 1.0) else r2
        if s < 0.0 or s > 1.0:
            return p0
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        return h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1

    @njit(cache=False)
    def nb_rk4_sweep(freqs, csp, h_max, tol_db, max_periods):
        n_f = freqs.shape[0]
        res = np.empty((n_f, 4))          # body dB, axle dB, periods, steps
        y = np.empty(8)
        yt = np.empty(8)
        k1 = np.empty(8)
        k2 = np.empty(8)
        k3 = np.empty(8)
        k4 = np.empty(8)
        for fi in range(n_f):
            f = freqs[fi]
            omega = 2.0 * math.pi * f
            period = 1.0 / f
            n = int(math.ceil(period / h_max - 1e-9))
            h = period / n
            for i in range(8):
                y[i] = 0.0
            y[0] = P0
            y[1] = P0
            prev1 = -1.0
            prev2 = -1.0
            ok = 0
            k = 0
            steps = 0
            while True:
                t0 = k * period
                hi1 = y[2]
                lo1 = y[2]
                hi2 = y[3]
                lo2 = y[3]
                for s in range(n):
                    t = t0 + s * h
                    a1, a2, v1, v2 = y[2], y[3], y[4], y[5]
                    nb_rhs(t, y, k1, csp, omega)
                    for i in range(8):
                        yt[i] = y[i] + 0.5 * h * k1[i]
                    nb_rhs(t + 0.5 * h, yt, k2, csp, omega)
                    for i in range(8):
                        yt[i] = y[i] + 0.5 * h * k2[i]
                    nb_rhs(t + 0.5 * h, yt, k3, csp, omega)
                    for i in range(8):
                        yt[i] = y[i] + h * k3[i]
                    nb_rhs(t + h, yt, k4, csp, omega)
                    for i in range(8):
                        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                    steps += 1
                    b1, b2, w1, w2 = y[2], y[3], y[4], y[5]
                    hi1 = max(hi1, b1)
                    lo1 = min(lo1, b1)
                    hi2 = max(hi2, b2)
                    lo2 = min(lo2, b2)
                    if v1 * w1 < 0.0:
                        e = nb_hermite_extremum(a1, b1, v1 * h, w1 * h)
                        hi1 = max(hi1, e)
                        lo1 = min(lo1, e)
                    if v2 * w2 < 0.0:
                        e = nb_hermite_extremum(a2, b2, v2 * h, w2 * h)
                        hi2 = max(hi2, e)
                        lo2 = min(lo2, e)
                pp1 = hi1 - lo1
                pp2 = hi2 - lo2
                k += 1
                if prev1 > 0.0:
                    d1 = abs(20.0 * math.log10(pp1 / prev1))
                    d2 = abs(20.0 * math.log10(pp2 / prev2))
                    if d1 < tol_db and d2 < tol_db:
                        ok += 1
                    else:
                        ok = 0
                    if ok == 2 or k >= max_periods:
                        break
                prev1 = pp1
                prev2 = pp2
            res[fi, 0] = 20.0 * math.log10(pp2 / (2.0 * X0))
            res[fi, 1] = 20.0 * math.log10(pp1 / (2.0 * X0))
            res[fi, 2] = k if ok == 2 else -k
            res[fi, 3] = steps
        return res

    def make_rhs_nb(csp, omega):
        out = np.empty(8)

        def rhs(t, y):
            nb_rhs(t, y, out, csp, omega)
            return out.copy()
        return rhs


def cpu_name():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()


def timed(fn, repeats):
    samples, result = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        result = fn()
        samples.append(time.perf_counter() - t)
    return statistics.median(samples), samples, result


def print_table(rows, extra_name, extra_fmt):
    print(f"    {'f (Hz)':>6} {'body dB':>10} {'axle dB':>10} {'periods':>8} "
          f"{extra_name:>10}")
    for f, r in zip(FREQS, rows):
        print(f"    {f:6.0f} {r[0]:10.4f} {r[1]:10.4f} {r[2]:8d} {extra_fmt(r[3]):>10}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="one timing run per case")
    ap.add_argument("--budget", type=float, default=60.0,
                    help="seconds allowed for the three LSODA timing runs of one case "
                         "before fewer frequencies are timed (default 60)")
    ap.add_argument("--toolkit", nargs=2, metavar=("JSON_3E9", "JSON_150E9"),
                    help="`suspension freq --actuator hydraulic ... --json` outputs at "
                         "Csp = 3e-5 and 1.5e-3: print the differences")
    args = ap.parse_args()
    repeats = 1 if args.quick else 3
    toolkit = {}
    if args.toolkit:
        for (name, _, _), path in zip(CASES, args.toolkit):
            with open(path) as fh:
                points = json.load(fh)["points"]
            toolkit[name] = {p["freq_hz"]: (p["body_db"], p["axle_db"]) for p in points}

    print("Python peer of the toolkit's hydraulic sweep (tools/peer_hydraulic.py)")
    print(f"  python {platform.python_version()}, numpy {np.__version__}, "
          f"scipy {scipy.__version__}, numba "
          f"{numba.__version__ if numba is not None else 'not installed'}")
    print(f"  machine: {cpu_name()}; one thread")
    print(f"  lam = {LAM} N/m (design value), ka = {KA}, kd = {KD}, kv - kd = "
          f"{KV_MINUS_KD}; X0 = {X0} m; tolerance {TOL_DB} dB, two periods in a row, "
          f"from the zero state")
    results = {}
    for name, csp, h in CASES:
        print(f"\n== {name}, Kf = {KF}, Xmax = {XMAX} ==")
        # (a) LSODA, pure-Python right-hand side. One probe point decides how many
        # frequencies fit the budget (the sweep time is dominated by the high
        # frequencies, which need the most periods, and by the stiff case).
        t = time.perf_counter()
        probe = lsoda_point(15.0, make_rhs(csp, 2.0 * math.pi * 15.0))
        probe_s = time.perf_counter() - t
        estimate = probe_s * len(FREQS) * repeats  # the 15 Hz point is among the slowest
        if estimate <= args.budget:
            freqs = FREQS
        else:
            freqs = [1.0, 8.0, 15.0]
        med, samples, rows = timed(lambda: lsoda_sweep(csp, freqs), repeats)
        print(f"  (a) scipy LSODA, Python RHS, rtol {RTOL}: ", end="")
        if freqs is FREQS:
            print(f"sweep {med:.3f} s (median of {repeats}: "
                  + ", ".join(f"{s:.3f}" for s in samples) + ")")
            full_rows = rows
        else:
            scale = len(FREQS) / len(freqs)
            print(f"{med:.3f} s for {len(freqs)} frequencies {freqs} (median of "
                  f"{repeats}); 15-point sweep EXTRAPOLATED x{scale:.0f}: "
                  f"~{med * scale:.1f} s")
            full_rows = None
        if full_rows is not None:
            print_table(rows, "nfev", lambda v: f"{v:d}")
        else:
            for f, r in zip(freqs, rows):
                print(f"    {f:6.0f} {r[0]:10.4f} {r[1]:10.4f} {r[2]:8d} {r[3]:10d}")
        results[(name, "lsoda")] = (freqs, rows)

        if numba is None:
            print("  (b), (c): numba not installed, skipped")
            continue
        # (b) numba RK4; the warm-up call compiles on the first case only
        fr = np.array(FREQS)
        t = time.perf_counter()
        nb_rk4_sweep(np.array([15.0]), csp, h, TOL_DB, MAX_PERIODS)
        warm_s = time.perf_counter() - t
        med, samples, res = timed(
            lambda: nb_rk4_sweep(fr, csp, h, TOL_DB, MAX_PERIODS), repeats)
        print(f"  (b) numba RK4, h <= {h * 1e3:g} ms: sweep {med:.4f} s (median of "
              f"{repeats}: " + ", ".join(f"{s:.4f}" for s in samples)
              + f"; warm-up call {warm_s:.2f} s, excluded"
              + (", incl. the JIT compile)" if name == CASES[0][0] else ")"))
        rows_b = [(r[0], r[1], int(r[2]), int(r[3])) for r in res]
        print_table(rows_b, "RK4 steps", lambda v: f"{v:d}")
        if any(r[2] < 0 for r in rows_b):
            print("    (negative periods: not periodic within the limit)")
        results[(name, "rk4")] = (FREQS, rows_b)
        # (c) LSODA with the jitted right-hand side
        make_rhs_nb(csp, 1.0)(0.0, y_start())  # nb_rhs is compiled already; warm-up
        med_c, samples_c, rows_c = timed(
            lambda: lsoda_sweep(csp, freqs, make_rhs_nb), repeats)
        label = "sweep" if freqs is FREQS else f"{len(freqs)} frequencies"
        print(f"  (c) scipy LSODA, numba RHS: {label} {med_c:.3f} s (median of {repeats})"
              + ("" if freqs is FREQS else
                 f"; 15-point sweep EXTRAPOLATED ~{med_c * len(FREQS) / len(freqs):.1f} s"))
        worst = max(max(abs(a[0] - b[0]), abs(a[1] - b[1])) for a, b in zip(rows, rows_c))
        print(f"      same dB as (a) within {worst:.1e} dB")
        if freqs is FREQS:
            worst = max(max(abs(a[0] - b[0]), abs(a[1] - b[1]))
                        for a, b in zip(rows, rows_b))
            print(f"  largest |LSODA - RK4| difference: {worst:.2e} dB")
    for name, _, _ in CASES:
        if name not in toolkit:
            continue
        tk = toolkit[name]
        print(f"\n== toolkit (suspension freq --actuator hydraulic) vs this script, {name} ==")
        print(f"    {'f (Hz)':>6} {'tk body':>10} {'tk axle':>10} {'LSODA-tk body':>14} "
              f"{'LSODA-tk axle':>14} {'RK4-tk body':>12} {'RK4-tk axle':>12}")
        freqs_a, rows_a = results[(name, "lsoda")]
        a_by_f = dict(zip(freqs_a, rows_a))
        b_by_f = dict(zip(*results[(name, "rk4")])) if (name, "rk4") in results else {}
        worst = 0.0
        for f in FREQS:
            if f not in tk:
                continue
            body, axle = tk[f]
            cells = []
            for by_f in (a_by_f, b_by_f):
                if f in by_f:
                    d = (by_f[f][0] - body, by_f[f][1] - axle)
                    worst = max(worst, abs(d[0]), abs(d[1]))
                    cells.append(f"{d[0]:+.1e}")
                    cells.append(f"{d[1]:+.1e}")
                else:
                    cells += ["-", "-"]
            print(f"    {f:6.0f} {body:10.4f} {axle:10.4f} {cells[0]:>14} {cells[1]:>14} "
                  f"{cells[2]:>12} {cells[3]:>12}")
        print(f"    largest difference {worst:.1e} dB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
