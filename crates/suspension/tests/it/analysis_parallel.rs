//! Parallel runs keep the input order and report progress once per item.

use suspension::analysis::parallel::{default_threads, parallel_map};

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
