#!/usr/bin/env python3
"""Peer timings for the linear-analysis benchmarks (development tool, never run by tests).

Times a 10 000-point frequency response of the thesis rig's optimal closed loop (4 states,
all 8 outputs of the toolkit's benchmark) with scipy.signal.freqresp and
python-control's frequency_response, and one stationary covariance (Lyapunov) solve with
scipy.linalg.solve_continuous_lyapunov. Prints medians.

    python3 tools/peer_timings_analysis.py
"""
import statistics
import timeit

import numpy as np
import scipy
import scipy.linalg as sl
import scipy.signal as ss

try:
    import control
except ImportError:  # pragma: no cover
    control = None

M1, M2, LAM = 11.9, 72.3, 31500.0
A = np.array([[0, 0, 1, 0], [0, 0, 0, 1], [-LAM / M1, 0, 0, 0], [0, 0, 0, 0.0]])
B = np.array([[0], [0], [-1 / M1], [1 / M2]])
Q = np.array([[11, -1, 0, 0], [-1, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0.0]])
R = np.array([[1e-8]])
P = sl.solve_continuous_are(A, B, Q, R)
K = -(B.T @ P) / 1e-8
ACL = A + B @ K
G = np.array([[-1.0], [-1.0], [0.0], [0.0]])
# Eight outputs, as in the toolkit's benchmark (Y/X0 = s C (sI - A)^-1 g + D).
C = np.vstack([np.eye(4), ACL[3:4, :], [[1, -1, 0, 0]], K, [[0, 0, -1, 1]]])
D = np.zeros((8, 1))
W = 2 * np.pi * np.logspace(-1, 2, 10_000)


def median(fn, repeat=30):
    return statistics.median(timeit.repeat(fn, number=1, repeat=repeat))


def main():
    print(f"scipy {scipy.__version__}, numpy {np.__version__}")
    sys_ss = ss.StateSpace(ACL, G, C, D)
    t = median(lambda: [ss.freqresp((ACL, G, C[i : i + 1], D[i : i + 1]), w=W) for i in range(8)])
    print(f"scipy.signal.freqresp, 8 outputs x 10000 points: {t * 1e3:.2f} ms")
    if control is not None:
        print(f"python-control {control.__version__}")
        sys_c = control.ss(ACL, G, C, D)
        t = median(lambda: control.frequency_response(sys_c, W))
        print(f"control.frequency_response, 8 outputs x 10000 points: {t * 1e3:.2f} ms")
    t = median(lambda: sl.solve_continuous_lyapunov(ACL, -1e-4 * G @ G.T), repeat=200)
    print(f"scipy solve_continuous_lyapunov (4 states): {t * 1e6:.1f} us")
    del sys_ss


if __name__ == "__main__":
    main()
