//! Independent runs (one per frequency of a sweep, one per parameter value) spread over
//! threads, in input order, with a progress callback. Plain `std::thread::scope`: the
//! runs share nothing but an atomic work counter, so the result is the same whatever the
//! number of threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The number of threads to use by default: the available parallelism, at least 1.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `f(i, &items[i])` for every item, on up to `threads` threads (1 runs inline), results
/// in input order. `progress(done, total)` is called after each finished item, from the
/// thread that finished it, serialised by a lock, with `done` = 1, 2, …, `total` in order.
pub fn parallel_map<T, R, F, P>(items: &[T], threads: usize, f: F, progress: P) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(usize, &T) -> R + Sync,
    P: FnMut(usize, usize) + Send,
{
    let total = items.len();
    let threads = threads.clamp(1, total.max(1));
    // The count lives under the same lock as the callback, so `done` reaches the callback
    // in increasing order: a counter bumped outside the lock could let a thread holding
    // count 96 report after the one holding 97.
    let progress = Mutex::new((0usize, progress));
    let report = || {
        if let Ok(mut guard) = progress.lock() {
            let (done, p) = &mut *guard;
            *done += 1;
            p(*done, total);
        }
    };
    if threads == 1 {
        return items
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let r = f(i, t);
                report();
                r
            })
            .collect();
    }
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<R>>> = (0..total).map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= total {
                    break;
                }
                let r = f(i, &items[i]);
                if let Ok(mut slot) = slots[i].lock() {
                    *slot = Some(r);
                }
                report();
            });
        }
    });
    slots
        .into_iter()
        .map(|m| {
            m.into_inner()
                .ok()
                .flatten()
                .expect("every slot is filled by the scope above")
        })
        .collect()
}
