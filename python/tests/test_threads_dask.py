"""The GIL is released while Rust computes, and a Dask cluster gives the local rows."""

import os
import threading
import time

import pytest

import suspension as sp

STUDY = sp.Study.preset("thesis-rig")
VARY = {"vehicle.body_mass": sp.normal(72.3, 5)}


def long_call():
    return sp.batch(STUDY, vary=VARY, n=3000, seed=1, points=15, threads=1)


def test_a_python_thread_runs_while_rust_computes():
    done = threading.Event()
    ticks = [0]

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    start = time.perf_counter()
    rows = long_call()
    seconds = time.perf_counter() - start
    done.set()
    counter.join()
    assert len(rows) == 3000
    # With the GIL held for the whole call the counter would stand still; released, it
    # counts millions of times per second (asserted: 1e4 per second, far below that).
    assert ticks[0] > 1e4 * seconds, (ticks[0], seconds)


def test_two_calls_in_threads_overlap():
    # Each call's interval (start, end) on the wall clock: with the GIL held inside the
    # Rust call, the second thread could not even enter its call until the first had
    # returned, so the intervals would be disjoint. Released, they overlap for nearly
    # the whole of the shorter one, however loaded the machine is. (A wall-time ratio of
    # the two calls against one, < 1.6×, holds on an idle 2-core machine but not on a
    # shared one, so the overlap is what is asserted.)
    one = long_call()
    spans = [None, None]
    results = [None, None]
    barrier = threading.Barrier(2)

    def run(i):
        barrier.wait()
        t0 = time.perf_counter()
        results[i] = long_call()
        spans[i] = (t0, time.perf_counter())

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] == one and results[1] == one
    (a0, a1), (b0, b1) = spans
    overlap = min(a1, b1) - max(a0, b0)
    shorter = min(a1 - a0, b1 - b0)
    assert overlap > 0.5 * shorter, (spans, overlap, shorter)


dd = pytest.importorskip("dask.distributed")


@pytest.fixture(scope="module")
def client():
    cluster = dd.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None)
    c = dd.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_rows_equal_local_rows_bit_for_bit(client):
    local = sp.batch(STUDY, vary=VARY, n=200, seed=3)
    remote = sp.batch(STUDY, vary=VARY, n=200, seed=3, client=client, chunks=7)
    assert remote == local
    part = sp.batch(STUDY, vary=VARY, n=200, seed=3, shard=(1, 4), client=client, chunks=3)
    assert part == local[50:100]
    hyd = dict(job="freq:hydraulic", points=3)
    assert sp.batch(STUDY, vary=VARY, n=6, seed=3, client=client, **hyd) == sp.batch(
        STUDY, vary=VARY, n=6, seed=3, **hyd
    )


def test_dask_reruns_a_killed_workers_chunks(client):
    import signal

    local = sp.batch(STUDY, vary=VARY, n=2000, seed=5, job="freq", points=15)
    pids = client.run(os.getpid)  # {worker address: its process id}
    victim_address, victim = min(pids.items(), key=lambda item: item[1])
    killed_at = []

    def kill_one_when_busy():
        # SIGKILL of one worker process mid-run, as soon as the scheduler has given it a
        # chunk (not after a fixed sleep, which an idle fast machine can outlast): its
        # nanny starts a new one and the scheduler reruns the tasks the dead worker held.
        deadline = time.perf_counter() + 60
        while time.perf_counter() < deadline:
            if client.processing().get(victim_address):
                break
            time.sleep(0.005)
        os.kill(victim, signal.SIGKILL)
        killed_at.append(time.perf_counter())

    killer = threading.Thread(target=kill_one_when_busy)
    killer.start()
    remote = sp.batch(STUDY, vary=VARY, n=2000, seed=5, job="freq", points=15,
                      client=client, chunks=40)
    finished_at = time.perf_counter()
    killer.join()
    assert killed_at and killed_at[0] < finished_at, "the worker was killed after the run"
    assert remote == local
    client.wait_for_workers(2, timeout=60)
    assert victim not in client.run(os.getpid).values()  # it really died and was replaced
