"""Timings of the Python package (for the report; not run by the tests or CI).

Usage: python python/bench.py [--runs N] [--threads 1 2] [--skip-dask] [--design-only]
"""

import argparse
import os
import sys
import time
import timeit

# Run as `python python/bench.py`, the script's folder (the package's source, without the
# compiled extension) would shadow the installed package: drop it from the path.
_here = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or os.curdir) != _here]

import suspension as sp  # noqa: E402
from suspension import _core  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=10_000)
    p.add_argument("--skip-dask", action="store_true")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts of the batch")
    p.add_argument("--design-only", action="store_true", help="only the design overhead")
    args = p.parse_args()
    study = sp.Study.preset("thesis-rig")

    # The binding's overhead on `design`, two ways. (1) Paired: the extension sums the
    # time its `design` calls spend in the Rust computation (`Design::compute`, i.e.
    # `suspension::design`); each Python call is timed alone and its overhead is its
    # wall time minus that sum for the same call: argument checks, GIL release and
    # re-acquisition, the result objects, and dropping the previous result (its
    # DesignReport freed). The median over the calls resists preemption on a shared
    # machine. (2) Separate loops: the same Rust work in a Rust loop against
    # `timeit` of `sp.design` (noisier: two loops, two cache states).
    import statistics

    clock = time.perf_counter_ns
    sp.design(study)
    overheads = []
    _core._design_compute_seconds()
    for _ in range(5000):
        t0 = clock()
        sp.design(study)
        t1 = clock()
        overheads.append((t1 - t0) * 1e-9 - _core._design_compute_seconds())
    overheads.sort()
    med = statistics.median(overheads)
    p10, p90 = overheads[len(overheads) // 10], overheads[9 * len(overheads) // 10]
    rust = _core._time_design(study, 2000)
    py = min(timeit.repeat(lambda: sp.design(study), number=1000, repeat=5)) / 1000
    _core._design_compute_seconds()
    print(f"design: Rust (suspension::design, Rust loop) {rust*1e6:.1f} µs, sp.design {py*1e6:.1f} µs; "
          f"overhead per call: median {med*1e6:.2f} µs (p10 {p10*1e6:.2f}, p90 {p90*1e6:.2f}) paired, "
          f"{(py-rust)*1e6:.1f} µs from the two loops")
    first = min(timeit.repeat(lambda: sp.design(study)["lqr"]["k"], number=200, repeat=5)) / 200
    whole = min(timeit.repeat(lambda: dict(sp.design(study)), number=50, repeat=5)) / 50
    cli = min(timeit.repeat(lambda: _core.run_cli(["design", "--json"] + study.cli_args()), number=50, repeat=5)) / 50
    print(f"sp.design(study)['lqr']['k'] {first*1e6:.1f} µs; dict(sp.design(study)) (every key, LQOF "
          f"included) {whole*1e6:.1f} µs; run_cli design --json text {cli*1e6:.1f} µs")
    fr = min(timeit.repeat(lambda: sp.freq(study, "optimal", [1.0, 2.0]), number=200, repeat=5)) / 200
    print(f"sp.freq ideal, 2 points (design included): {fr*1e6:.1f} µs")
    print(f"load average {os.getloadavg()}, {os.cpu_count()} CPUs")
    if args.design_only:
        return

    vary = {"vehicle.body_mass": sp.normal(72.3, 0.0)}  # every run at the preset
    # More than 100 000 independent runs (10 000 sweeps × 15 frequencies) is over the
    # default budget: allow_large, as `suspension batch --allow-large`.
    job = dict(job="freq:hydraulic", points=15, allow_large=True)
    for threads in args.threads:
        t0 = time.perf_counter()
        rows = sp.batch(study, vary=vary, n=args.runs, seed=1, threads=threads, **job)
        dt = time.perf_counter() - t0
        assert len(rows) == args.runs and all(r["error"] is None for r in rows)
        print(f"batch {args.runs} × 15-point hydraulic sweeps, {threads} thread(s): {dt:.1f} s, "
              f"{args.runs/dt:.1f} runs/s, {dt/args.runs*1e3:.2f} ms/run; load average {os.getloadavg()}")
    if not args.skip_dask:
        from dask.distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, Client(cl) as c:
            sp.batch(study, vary=vary, n=4, seed=1, client=c, **job)  # warm the workers
            t0 = time.perf_counter()
            rows = sp.batch(study, vary=vary, n=args.runs, seed=1, client=c, **job)
            dt = time.perf_counter() - t0
            print(f"batch on LocalCluster(2 workers × 1 thread): {dt:.1f} s, {args.runs/dt:.1f} runs/s")
            t0 = time.perf_counter()
            sp.batch(study, vary={"vehicle.body_mass": [72.3]}, client=c, chunks=1)
            print(f"Dask overhead of one one-run task: {(time.perf_counter()-t0)*1e3:.1f} ms")
    print(f"load average {os.getloadavg()}, {os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()
