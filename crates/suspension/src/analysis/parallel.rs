//! Independent runs (one per frequency of a sweep, one per parameter value, one per start
//! of a fit, one per section of the report) spread over threads, in input order, with a
//! progress callback.
//!
//! All the threads come from one work-stealing pool (`rayon`), so parallel runs nest
//! without multiplying threads: a [`parallel_map`] inside another one, or inside
//! [`with_pool`], runs on the pool it is already in. What a thread count means:
//!
//! - [`with_pool`]`(n, f)` runs `f` in a pool of exactly `n` worker threads; every
//!   [`parallel_map`] inside `f`, at any depth, shares those `n` threads, so at most `n`
//!   threads compute at once (the caller of `with_pool` only waits). This is what a
//!   command's `--threads N` is: one pool of N threads for the whole command.
//! - [`parallel_map`]`(items, threads, ..)` inside a pool runs at most
//!   `min(threads, items, pool size)` items at once on that pool; outside any pool it
//!   builds one of `min(threads, items)` threads for the call (the caller waits).
//! - `threads == 1` runs inline on the calling thread, in order.
//!
//! The runs share nothing but an atomic work counter and the progress lock, and each
//! item's result is computed by the same code whichever thread runs it, so the results
//! are bit-identical for any thread count.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Stack of each pool thread, in bytes. A thread that waits for its own nested runs
/// steals other queued work onto the same stack (a report section, then a sweep point
/// of another section), so it holds up to a few runs' frames at once: 16 MiB is twice a
/// main thread's usual 8 MiB and eight times a spawned thread's default 2 MiB. It is
/// reserved address space, committed only as it is used.
const POOL_STACK_BYTES: usize = 16 << 20;

/// The number of threads to use by default: the available parallelism, at least 1.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// A pool of `threads` threads (at least 1), or `None` where the system cannot start them.
fn build_pool(threads: usize) -> Option<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .stack_size(POOL_STACK_BYTES)
        .thread_name(|i| format!("suspension-{i}"))
        .build()
        .ok()
}

/// Run `f` in a new pool of `threads` worker threads (at least 1) and return its result:
/// every [`parallel_map`] inside `f`, nested or not, runs on those threads, so at most
/// `threads` threads compute at once whatever the nesting. The calling thread waits.
///
/// Where the system cannot start the threads, `f` runs inline on the calling thread
/// instead; the results are the same (they do not depend on the thread count), only
/// slower.
pub fn with_pool<R, F>(threads: usize, f: F) -> R
where
    R: Send,
    F: FnOnce() -> R + Send,
{
    match build_pool(threads) {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

/// `f(i, &items[i])` for every item, on up to `threads` threads (1 runs inline), results
/// in input order. `progress(done, total)` is called after each finished item, from the
/// thread that finished it, serialised by a lock, with `done` = 1, 2, …, `total` in order.
///
/// Inside a pool (a [`with_pool`], or a `parallel_map` around this one) the items run on
/// that pool's threads, at most `threads` of them at once; outside any pool the call
/// builds a pool of `min(threads, items.len())` threads for itself. Where the system
/// cannot start threads the items run inline, with the same results.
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
    let inline = || {
        items
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let r = f(i, t);
                report();
                r
            })
            .collect()
    };
    if threads == 1 {
        return inline();
    }
    let on_pool = || {
        // Never more runners than the pool has threads: a runner beyond that would only
        // find the counter exhausted once it got a thread.
        let runners = threads.min(rayon::current_num_threads()).max(1);
        let next = AtomicUsize::new(0);
        let slots: Vec<Mutex<Option<R>>> = (0..total).map(|_| Mutex::new(None)).collect();
        // `runners` tasks each take the next unclaimed item until none is left: at most
        // `runners` items of this call run at once, and a slow item does not hold up the
        // others. A thread waiting at the end of the scope runs other queued work of the
        // pool (nested runs included) instead of idling.
        rayon::scope(|scope| {
            for _ in 0..runners {
                scope.spawn(|_| loop {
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
    };
    if rayon::current_thread_index().is_some() {
        return on_pool();
    }
    match build_pool(threads) {
        Some(pool) => pool.install(on_pool),
        None => inline(),
    }
}
