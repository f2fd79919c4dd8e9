//! Parallel batches (rayon): `udot_batch` and `simulate_batch`, with the GIL
//! released. Each row is computed exactly as the serial call computes it (its
//! own workspace, the same operations), so the results are the same bits
//! whatever the number of threads.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use kane::{Model, Workspace};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::callbacks::TauGuard;
use crate::errors::{clear_pending, value_error};

/// A rayon pool of the binding's own (never rayon's global pool: a process
/// forked by `multiprocessing` inherits a pool whose threads it does not
/// have, so pools are per process, see [`pool`]).
pub struct Pool(Arc<rayon::ThreadPool>);

impl Pool {
    /// Runs `f` inside the pool.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.0.install(f)
    }
}

/// The pools of this process, by size, and the process they belong to.
struct Pools {
    pid: u32,
    by_size: HashMap<usize, Arc<rayon::ThreadPool>>,
}

/// The pool of `threads` threads (None: one per core; `ValueError` for 0).
/// In a forked child the parent's pools are abandoned (their threads do not
/// exist there) and new ones started.
pub fn pool(threads: Option<usize>) -> PyResult<Pool> {
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let n = match threads {
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    if n == 0 || n > 1024 {
        return Err(value_error(format!(
            "`threads` = {n} must be between 1 and 1024 (or None for all cores)"
        )));
    }
    let pid = std::process::id();
    let mut pools = POOLS
        .get_or_init(|| {
            Mutex::new(Pools {
                pid,
                by_size: HashMap::new(),
            })
        })
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if pools.pid != pid {
        // Forked: the inherited pools have no threads here. Leak them (their
        // drop would signal threads that do not exist).
        std::mem::forget(std::mem::take(&mut pools.by_size));
        pools.pid = pid;
    }
    if let Some(p) = pools.by_size.get(&n) {
        return Ok(Pool(p.clone()));
    }
    let p = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| value_error(format!("cannot start {n} threads: {e}")))?;
    let p = Arc::new(p);
    pools.by_size.insert(n, p.clone());
    Ok(Pool(p))
}

/// The error of the lowest failing row (deterministic whatever the
/// scheduling).
pub struct FirstError<E> {
    slot: Mutex<Option<(usize, E)>>,
}

impl<E> FirstError<E> {
    /// No error yet.
    pub fn new() -> Self {
        FirstError {
            slot: Mutex::new(None),
        }
    }

    /// Records the error of row `i` if it is the lowest so far.
    pub fn record(&self, i: usize, e: E) {
        clear_pending();
        let mut s = self.slot.lock().unwrap_or_else(|p| p.into_inner());
        if s.as_ref().is_none_or(|(j, _)| i < *j) {
            *s = Some((i, e));
        }
    }

    /// The lowest failing row and its error.
    pub fn take(self) -> Option<(usize, E)> {
        self.slot.into_inner().unwrap_or_else(|p| p.into_inner())
    }
}

/// du/dt of `n` rows; the first failing row and its error on failure.
pub fn udot_rows(
    model: &Model,
    pool: &Pool,
    n: usize,
    q: &[f64],
    u: &[f64],
    t: Option<&[f64]>,
    tau: Option<&[f64]>,
) -> Result<Vec<f64>, (usize, kane::Error)> {
    let (nq, nu) = (model.nq(), model.nu());
    let mut out = vec![0.0; n * nu];
    let errors = FirstError::new();
    let row = |ws: &mut Workspace, i: usize, out: &mut [f64]| {
        let ti = t.map_or(0.0, |t| t[i]);
        let _tau = TauGuard::new(tau.map(|x| &x[i * nu..(i + 1) * nu]));
        let qi = &q[i * nq..(i + 1) * nq];
        let ui = &u[i * nu..(i + 1) * nu];
        if let Err(e) = model.udot(ws, ti, qi, ui, out) {
            errors.record(i, kane::Error::from(e));
        }
    };
    if nu == 0 {
        // Nothing to write; still evaluate every row for its errors.
        let mut ws = Workspace::new(model);
        for i in 0..n {
            row(&mut ws, i, &mut []);
        }
    } else {
        pool.install(|| {
            out.par_chunks_mut(nu)
                .enumerate()
                .with_min_len(16)
                .for_each_init(|| Workspace::new(model), |ws, (i, o)| row(ws, i, o));
        });
    }
    match errors.take() {
        None => Ok(out),
        Some(e) => Err(e),
    }
}

/// A Python exception of the same class as `err` with message `msg` (and
/// the same cause).
pub fn same_type(py: Python<'_>, err: &PyErr, msg: String) -> PyErr {
    let ty = err.get_type(py);
    match ty.call1((msg,)) {
        Ok(value) => {
            let e = PyErr::from_value(value);
            e.set_cause(py, err.cause(py));
            e
        }
        Err(e) => e,
    }
}
