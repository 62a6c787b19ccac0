//! Parallel runs keep the input order and report progress once per item.

use std::collections::HashSet;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Barrier, Mutex};

use suspension::analysis::parallel::{default_threads, parallel_map, with_pool};

#[test]
fn results_are_in_input_order_for_any_thread_count() {
    let items: Vec<u64> = (0..97).collect();
    let serial: Vec<u64> = items.iter().map(|v| v * v + 1).collect();
    // Repeated: an ordering race between threads shows only on some runs.
    for threads in [1, 2, 3, 8, 200].repeat(20) {
        let mut calls = 0;
        let mut last = 0;
        let r = parallel_map(
            &items,
            threads,
            |_, v| v * v + 1,
            |done, total| {
                calls += 1;
                // `done` counts up by one per call, whichever thread finishes first.
                assert_eq!(done, calls, "{threads} threads");
                last = done;
                assert_eq!(total, 97);
            },
        );
        assert_eq!(r, serial, "{threads} threads");
        assert_eq!((calls, last), (97, 97));
    }
    assert!(default_threads() >= 1);
    let empty: Vec<u64> = Vec::new();
    assert!(parallel_map(&empty, 4, |_, v| *v, |_, _| {}).is_empty());
}

/// A floating-point workload whose result depends on the order of its operations:
/// a few hundred steps of a chaotic map mixed with transcendental functions, so any
/// reordering or a different code path would change the last bits.
fn workload(seed: f64) -> f64 {
    let mut x = 0.1 + 0.8 * (seed * 0.618_033_988_749_895).fract();
    let mut sum = 0.0;
    for k in 0..400 {
        x = 3.9 * x * (1.0 - x);
        sum += (x * k as f64).sin() / (1.0 + x.exp());
    }
    sum
}

/// The bits of every result, for exact comparison (NaN-safe, and -0.0 differs from 0.0).
fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn floating_point_results_are_bit_identical_for_any_thread_count() {
    let items: Vec<f64> = (0..61).map(|i| i as f64 * 1.37 + 0.5).collect();
    let serial: Vec<f64> = items.iter().map(|&v| workload(v)).collect();
    for threads in [1, 2, 3, 8] {
        let r = parallel_map(&items, threads, |_, &v| workload(v), |_, _| {});
        assert_eq!(bits(&r), bits(&serial), "{threads} threads");
    }
}

#[test]
fn nested_results_are_bit_identical_for_any_thread_count() {
    let outer: Vec<f64> = (0..13).map(|i| i as f64 * 0.71 + 0.2).collect();
    let inner: Vec<f64> = (0..17).map(|j| j as f64 * 0.29 + 0.1).collect();
    // Each outer item sums its inner results in input order, so the serial reference is
    // the same sequence of floating-point operations.
    let serial: Vec<f64> = outer
        .iter()
        .map(|&a| inner.iter().map(|&b| workload(a + b)).sum())
        .collect();
    for outer_threads in [1, 2, 3, 8] {
        for inner_threads in [1, 2, 3, 8] {
            let run = || {
                parallel_map(
                    &outer,
                    outer_threads,
                    |_, &a| {
                        let mut calls = 0;
                        let r = parallel_map(
                            &inner,
                            inner_threads,
                            |_, &b| workload(a + b),
                            |done, total| {
                                calls += 1;
                                assert_eq!((done, total), (calls, inner.len()));
                            },
                        );
                        assert_eq!(calls, inner.len());
                        r.iter().sum::<f64>()
                    },
                    |_, _| {},
                )
            };
            let label = format!("{outer_threads} outer, {inner_threads} inner threads");
            assert_eq!(bits(&run()), bits(&serial), "{label}");
            // The same inside a pool of another size: the pool changes who runs an item,
            // never its result.
            for pool in [1, 2, 5] {
                assert_eq!(
                    bits(&with_pool(pool, run)),
                    bits(&serial),
                    "{label}, pool {pool}"
                );
            }
        }
    }
}

/// The distinct threads that ran the innermost items of a nested run, and the most
/// innermost items that were running at one time.
fn nested_threads(
    outer_threads: usize,
    inner_threads: usize,
) -> (HashSet<std::thread::ThreadId>, usize) {
    let ids = Mutex::new(HashSet::new());
    let running = AtomicUsize::new(0);
    let most = AtomicUsize::new(0);
    let outer: Vec<f64> = (0..8).map(|i| i as f64).collect();
    let inner: Vec<f64> = (0..24).map(|j| j as f64 * 0.5).collect();
    parallel_map(
        &outer,
        outer_threads,
        |_, &a| {
            parallel_map(
                &inner,
                inner_threads,
                |_, &b| {
                    let now = running.fetch_add(1, Ordering::SeqCst) + 1;
                    most.fetch_max(now, Ordering::SeqCst);
                    ids.lock().unwrap().insert(std::thread::current().id());
                    let r = workload(a + b);
                    running.fetch_sub(1, Ordering::SeqCst);
                    r
                },
                |_, _| {},
            )
        },
        |_, _| {},
    );
    (ids.into_inner().unwrap(), most.into_inner())
}

#[test]
fn nested_runs_share_one_pool_instead_of_multiplying_threads() {
    let caller = std::thread::current().id();
    // Outside any pool, the outer call builds a pool of 2 threads and the inner calls run
    // on it: 2 threads in all, not 2 + 2 x 2. The caller only waits.
    let (ids, most) = nested_threads(2, 2);
    assert!(ids.len() <= 2, "{} threads", ids.len());
    assert!(!ids.contains(&caller));
    assert!(most <= 2, "{most} items at once");
    // Inside a pool of 2, however many threads each call asks for.
    for (outer, inner) in [(2, 2), (8, 8), (1, 8), (8, 1)] {
        let (ids, most) = with_pool(2, || nested_threads(outer, inner));
        assert!(ids.len() <= 2, "{outer}/{inner}: {} threads", ids.len());
        assert!(!ids.contains(&caller), "{outer}/{inner}");
        assert!(most <= 2, "{outer}/{inner}: {most} items at once");
    }
    // A pool of 1 runs everything on its one thread.
    let (ids, most) = with_pool(1, || nested_threads(8, 8));
    assert_eq!((ids.len(), most), (1, 1));
    // threads = 1 outside any pool runs inline on the caller.
    let (ids, most) = nested_threads(1, 1);
    assert_eq!(ids.into_iter().collect::<Vec<_>>(), vec![caller]);
    assert_eq!(most, 1);
}

#[test]
fn a_call_inside_a_larger_pool_runs_at_most_its_threads_at_once() {
    let items: Vec<f64> = (0..64).map(|i| i as f64).collect();
    for threads in [1, 2, 3] {
        let running = AtomicUsize::new(0);
        let most = AtomicUsize::new(0);
        let r = with_pool(6, || {
            parallel_map(
                &items,
                threads,
                |_, &v| {
                    let now = running.fetch_add(1, Ordering::SeqCst) + 1;
                    most.fetch_max(now, Ordering::SeqCst);
                    let r = workload(v);
                    running.fetch_sub(1, Ordering::SeqCst);
                    r
                },
                |_, _| {},
            )
        });
        assert!(most.into_inner() <= threads, "{threads} threads");
        let serial: Vec<f64> = items.iter().map(|&v| workload(v)).collect();
        assert_eq!(bits(&r), bits(&serial), "{threads} threads");
    }
    // with_pool returns its closure's value (0 threads is taken as 1).
    assert_eq!(with_pool(0, || 7), 7);
}

#[test]
fn a_pool_of_n_runs_n_items_at_once() {
    // Each item waits at a barrier until all of them have arrived, so the call returns
    // only if the pool really runs `n` items at once on `n` distinct threads.
    for n in [2, 3, 4] {
        let barrier = Barrier::new(n);
        let items: Vec<usize> = (0..n).collect();
        let ids = with_pool(n, || {
            parallel_map(
                &items,
                n,
                |_, _| {
                    barrier.wait();
                    std::thread::current().id()
                },
                |_, _| {},
            )
        });
        let distinct: HashSet<_> = ids.into_iter().collect();
        assert_eq!(distinct.len(), n);
    }
}
