"""Timings of the Python package (for the report; not run by the tests or CI).

Usage: python python/bench.py [--runs N] [--skip-dask]
"""

import argparse
import os
import time
import timeit

import suspension as sp
from suspension import _core


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=10_000)
    p.add_argument("--skip-dask", action="store_true")
    args = p.parse_args()
    study = sp.Study.preset("thesis-rig")

    n = 2000
    rust = _core._time_design(study, n)
    py = min(timeit.repeat(lambda: sp.design(study), number=200, repeat=5)) / 200
    cli = min(timeit.repeat(lambda: _core.run_cli(["design", "--json"] + study.cli_args()), number=200, repeat=5)) / 200
    print(f"design: Rust {rust*1e6:.1f} µs, run_cli JSON text {cli*1e6:.1f} µs, sp.design {py*1e6:.1f} µs, "
          f"overhead {(py-rust)*1e6:.1f} µs")
    fr = min(timeit.repeat(lambda: sp.freq(study, "optimal", [1.0, 2.0]), number=200, repeat=5)) / 200
    print(f"sp.freq ideal, 2 points (design included): {fr*1e6:.1f} µs")

    vary = {"vehicle.body_mass": sp.normal(72.3, 0.0)}  # every run at the preset
    job = dict(job="freq:hydraulic", points=15)
    for threads in (1, 2):
        t0 = time.perf_counter()
        rows = sp.batch(study, vary=vary, n=args.runs, seed=1, threads=threads, **job)
        dt = time.perf_counter() - t0
        assert len(rows) == args.runs and all(r["error"] is None for r in rows)
        print(f"batch {args.runs} × 15-point hydraulic sweeps, {threads} thread(s): {dt:.1f} s, "
              f"{args.runs/dt:.1f} runs/s, {dt/args.runs*1e3:.2f} ms/run")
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
