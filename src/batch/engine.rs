//! The batch engine: workers pulling case indices from a shared counter,
//! each with its own state, results merged by case index.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

use super::{BatchError, Outcome, RunError};
use crate::Error;

/// The progress callback's shared part: the count of finished cases, and
/// whether the callback is still live (it is dropped after a panic).
struct Progress<'a> {
    callback: Option<&'a (dyn Fn(usize, usize) + Sync)>,
    total: usize,
    state: Mutex<ProgressState>,
}

struct ProgressState {
    completed: usize,
    live: bool,
}

impl<'a> Progress<'a> {
    fn new(callback: Option<&'a (dyn Fn(usize, usize) + Sync)>, total: usize) -> Self {
        Progress {
            callback,
            total,
            state: Mutex::new(ProgressState {
                completed: 0,
                live: true,
            }),
        }
    }

    /// One more case finished. The count and the call happen under the lock,
    /// so the callback sees 1, 2, ..., total in order, one call at a time.
    fn tick(&self) {
        let Some(callback) = self.callback else {
            return;
        };
        // The lock is never poisoned (the callback's panic is caught inside
        // it); `into_inner` keeps that true without a panic path.
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        state.completed += 1;
        if state.live {
            let completed = state.completed;
            let total = self.total;
            if catch_unwind(AssertUnwindSafe(|| callback(completed, total))).is_err() {
                state.live = false;
            }
        }
    }
}

/// The message of a caught panic: its `&str` or `String` payload (what
/// `panic!` and `assert!` produce), else a fixed description.
pub(super) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a payload that is not a string".to_string()
    }
}

/// One worker: takes case indices from `next` until none is left, runs each
/// with its own state, and returns `(index, outcome)` pairs.
fn work<C, W, R, FW, FR>(
    cases: &[C],
    next: &AtomicUsize,
    progress: &Progress<'_>,
    worker: &FW,
    run: &FR,
) -> Vec<(usize, Outcome<R>)>
where
    FW: Fn() -> Result<W, Error>,
    FR: Fn(&mut W, &C) -> Result<R, Error>,
{
    let mut state: Option<W> = None;
    let mut done = Vec::new();
    loop {
        // Relaxed suffices: the counter only hands out distinct indices; the
        // results travel back through the pool's join, which synchronizes.
        let index = next.fetch_add(1, Ordering::Relaxed);
        let Some(case) = cases.get(index) else {
            break;
        };
        let start = Instant::now();
        let caught = catch_unwind(AssertUnwindSafe(|| {
            let w = match &mut state {
                Some(w) => w,
                None => state.insert(worker()?),
            };
            run(w, case)
        }));
        let result = match caught {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(error)) => Err(RunError::Failed(error)),
            Err(payload) => {
                // The panic may have left the state half-updated.
                state = None;
                Err(RunError::Panicked {
                    message: panic_message(&*payload),
                })
            }
        };
        done.push((
            index,
            Outcome {
                result,
                wall_time: start.elapsed(),
            },
        ));
        progress.tick();
    }
    done
}

/// Runs the batch on `threads` workers (see [`Batch::run`](super::Batch::run)).
pub(super) fn execute<C, W, R, FW, FR>(
    threads: Option<usize>,
    callback: Option<&(dyn Fn(usize, usize) + Sync)>,
    cases: &[C],
    worker: FW,
    run: FR,
) -> Result<Vec<Outcome<R>>, BatchError>
where
    C: Sync,
    R: Send,
    FW: Fn() -> Result<W, Error> + Sync,
    FR: Fn(&mut W, &C) -> Result<R, Error> + Sync,
{
    if threads == Some(0) {
        return Err(BatchError::ZeroThreads);
    }
    let next = AtomicUsize::new(0);
    let progress = Progress::new(callback, cases.len());
    let job = || work(cases, &next, &progress, &worker, &run);
    // One case, one thread, or no `parallel` feature: the calling thread.
    let serial = cases.len() <= 1 || threads == Some(1) || cfg!(not(feature = "parallel"));
    let mut done = if serial {
        job()
    } else {
        // No more threads than cases.
        on_pool(threads.map(|n| n.min(cases.len())), job)?
    };
    // Every index in 0..len was taken exactly once (the counter hands each
    // out once, and every taken index is pushed): sorting by index puts
    // outcome i at position i.
    done.sort_unstable_by_key(|&(index, _)| index);
    debug_assert!(done.iter().enumerate().all(|(k, &(i, _))| k == i));
    debug_assert_eq!(done.len(), cases.len());
    Ok(done.into_iter().map(|(_, outcome)| outcome).collect())
}

/// Runs `job` once on each thread of a new pool of `threads` threads
/// (`None`: rayon's default count) and concatenates what they return.
#[cfg(feature = "parallel")]
fn on_pool<T, F>(threads: Option<usize>, job: F) -> Result<Vec<T>, BatchError>
where
    T: Send,
    F: Fn() -> Vec<T> + Sync,
{
    let pool = rayon::ThreadPoolBuilder::new()
        // 0 is rayon's "default count".
        .num_threads(threads.unwrap_or(0))
        .thread_name(|i| format!("kane-batch-{i}"))
        .build()
        .map_err(|e| BatchError::ThreadPool {
            threads,
            message: e.to_string(),
        })?;
    Ok(pool.broadcast(|_| job()).into_iter().flatten().collect())
}

/// Never called without the `parallel` feature (the batch is serial).
#[cfg(not(feature = "parallel"))]
fn on_pool<T, F>(_threads: Option<usize>, job: F) -> Result<Vec<T>, BatchError>
where
    F: Fn() -> Vec<T>,
{
    Ok(job())
}
