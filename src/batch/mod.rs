//! Batch runs: many independent simulations, in parallel, with one result
//! per case.
//!
//! A study rarely runs one simulation: a sweep of arm trajectories and mass
//! properties, a Monte Carlo dispersion, a set of initial states. [`Batch`]
//! runs a closure on every case of a slice and returns, in the order of the
//! cases, one [`Outcome`] each: the run's value or its [`RunError`], and the
//! run's wall time.
//!
//! * **Any simulation.** [`Batch::run`] takes a per-worker state (a
//!   workspace, an ODE system) and a closure `run(&mut state, &case)`, so
//!   that N initial states, N parameter sets of one model or N models are
//!   the same call; [`Batch::integrate`] is the ODE-layer shorthand for N
//!   initial value problems of one system with any stepper and output rule
//!   ([`Integrator`](crate::ode::Integrator), [`Output`](crate::ode::Output));
//!   [`run_cases`](crate::models::space_robot::run_cases) sweeps the space
//!   robot's [`SpaceRobotCase`](crate::models::space_robot::SpaceRobotCase)s.
//! * **Failures stay with their case.** A run that returns an error, and a
//!   run that panics (a user closure, a bug), are that case's
//!   [`RunError::Failed`] and [`RunError::Panicked`]; the other cases run
//!   on. A panic is caught with [`std::panic::catch_unwind`] (the panic hook
//!   still prints its message; a binary built with `panic = "abort"` aborts
//!   instead, as it does everywhere).
//! * **Deterministic.** Result `i` is `run(state, &cases[i])` and nothing
//!   else: the cases share no mutable state, results are stored by case
//!   index, and a worker's state is scratch that every run overwrites (the
//!   contract on `run`: its result must not depend on what earlier runs left
//!   in the state, which holds for a [`MultibodySystem`](crate::MultibodySystem),
//!   whose evaluations overwrite their workspace). So the results are bit
//!   for bit those of the cases run one by one, whatever the number of
//!   threads and whichever thread ran which case.
//! * **Bounded allocation.** One worker state per worker thread, built on
//!   the thread's first case and reused for all its later cases (rebuilt
//!   only after a panic, which may have left it half-updated); what each
//!   run allocates besides is the run's own business (see
//!   [`Batch::integrate`] and [`run_cases`](crate::models::space_robot::run_cases)).
//! * **Progress.** [`Batch::progress`] takes a callback `(completed, total)`,
//!   called once per finished case.
//! * **Threads.** [`Batch::threads`]: `None` (the default) uses rayon's
//!   default count (the `RAYON_NUM_THREADS` environment variable, else the
//!   number of logical CPUs); `Some(n)` builds a pool of `n` threads for the
//!   batch. With the default cargo feature `parallel` off, the same API runs
//!   every case on the calling thread.
//!
//! # Scheduling
//! Each worker takes the next case not yet taken when it finishes one (a
//! shared counter; dynamic scheduling, not fixed chunks), so cases of uneven
//! cost balance themselves. With cases of run times `t_i` on `p` workers the
//! batch's wall time `T_p` obeys Graham's bound for list scheduling,
//!
//! ```text
//! max( Σ t_i / p , max t_i )  ≤  T_p  ≤  Σ t_i / p + max t_i,
//! ```
//!
//! so the speedup `T_1 / T_p` approaches `p` once the batch holds many more
//! cases than workers (1,000 space robot cases of about 20 ms on 2 threads:
//! the bound's second term is 0.2 % of the first).
//!
//! # Example
//! N initial states of one model, integrated with RK45 to a uniform output
//! grid, with a progress count:
//!
//! ```
//! use kane::batch::{Batch, InitialValue};
//! use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
//! use kane::ode::{Integrator, Output, Rk45, Rk45Options};
//! use kane::MultibodySystem;
//! use std::sync::atomic::{AtomicUsize, Ordering};
//!
//! let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
//! let problems: Vec<InitialValue> = (0..8)
//!     .map(|k| {
//!         let mut y0 = Scenario::seed().initial_state();
//!         y0[10] += 0.01 * k as f64; // spin rate u4
//!         InitialValue { t0: 0.0, y0, t_end: 2.0 }
//!     })
//!     .collect();
//! let done = AtomicUsize::new(0);
//! let outcomes = Batch::new()
//!     .threads(Some(2))
//!     .progress(|_completed, _total| {
//!         done.fetch_add(1, Ordering::Relaxed);
//!     })
//!     .integrate(
//!         &problems,
//!         || Ok(MultibodySystem::new(robot.model())),
//!         |dim| Rk45::new(dim, Rk45Options::default()),
//!         |_| Integrator::new().output(Output::Interval(0.5)),
//!     )?;
//! assert_eq!(done.load(Ordering::Relaxed), 8);
//! for outcome in &outcomes {
//!     let solution = outcome.result.as_ref().expect("every case runs");
//!     assert_eq!(solution.t, [0.0, 0.5, 1.0, 1.5, 2.0]);
//! }
//! # Ok::<(), kane::Error>(())
//! ```

mod engine;
mod integrate;
mod outcome;

pub use integrate::InitialValue;
pub use outcome::{Outcome, RunError, Status};

// Defined below the error join (src/error/batch.rs), so that the join does
// not import this module and no import cycle runs through it.
pub use crate::error::batch::BatchError;

/// The progress callback: `(completed, total)`.
type ProgressFn<'p> = Box<dyn Fn(usize, usize) + Sync + 'p>;

/// The settings of a batch run: the thread count and the progress callback.
/// Build with [`Batch::new`] and the setters, then call [`Batch::run`] or
/// [`Batch::integrate`] (any number of times).
///
/// ```
/// use kane::batch::{Batch, RunError};
///
/// // A closure that fails on one case and panics on another: both stay
/// // with their case, the rest succeed, in the order of the cases.
/// let cases = [1.0, 4.0, -1.0, f64::NAN, 9.0];
/// let outcomes = Batch::new().threads(Some(2)).run(
///     &cases,
///     || Ok(()),
///     |_, &x: &f64| {
///         assert!(!x.is_nan(), "case is NaN");
///         if x < 0.0 {
///             return Err(kane::EvalError::InvalidParameter {
///                 context: "square root".into(),
///                 name: "x",
///                 value: x,
///                 reason: "must be non-negative",
///             }
///             .into());
///         }
///         Ok(x.sqrt())
///     },
/// )?;
/// assert_eq!(outcomes[0].result, Ok(1.0));
/// assert_eq!(outcomes[1].result, Ok(2.0));
/// assert!(matches!(outcomes[2].result, Err(RunError::Failed(_))));
/// assert!(matches!(&outcomes[3].result, Err(RunError::Panicked { message }) if message == "case is NaN"));
/// assert_eq!(outcomes[4].result, Ok(3.0));
/// # Ok::<(), kane::batch::BatchError>(())
/// ```
pub struct Batch<'p> {
    threads: Option<usize>,
    progress: Option<ProgressFn<'p>>,
}

impl std::fmt::Debug for Batch<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Batch")
            .field("threads", &self.threads)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl Default for Batch<'_> {
    fn default() -> Self {
        Self::new()
    }
}

impl<'p> Batch<'p> {
    /// A batch with rayon's default thread count and no progress callback.
    pub fn new() -> Self {
        Batch {
            threads: None,
            progress: None,
        }
    }

    /// The number of worker threads: `None` for rayon's default (the
    /// `RAYON_NUM_THREADS` environment variable, else the number of logical
    /// CPUs), `Some(n)` for `n` (`Some(0)` is refused when the batch runs,
    /// with [`BatchError::ZeroThreads`]). The pool is built for each run
    /// (`Some(n)` is capped at the number of cases); `Some(1)`, or a single
    /// case, runs on the calling thread without a pool. Without the cargo
    /// feature `parallel`, every count runs on the calling thread.
    pub fn threads(mut self, threads: Option<usize>) -> Self {
        self.threads = threads;
        self
    }

    /// Sets the progress callback, called as `progress(completed, total)`
    /// after each case finishes (successfully or not), with `completed`
    /// taking each value `1..=total` exactly once, in increasing order. It
    /// is called from the worker threads, one call at a time (a lock
    /// serializes the calls, so keep it cheap: a terminal bar that redraws
    /// when its percentage changes, not a file write per case). A panic in
    /// the callback is caught; the callback is then not called again, and
    /// the runs go on unaffected.
    pub fn progress(mut self, progress: impl Fn(usize, usize) + Sync + 'p) -> Self {
        self.progress = Some(Box::new(progress));
        self
    }

    /// Runs `run(&mut state, &cases[i])` for every case, in parallel, and
    /// returns the outcomes in the order of `cases`.
    ///
    /// `worker()` builds a worker's state (a workspace, an ODE system, a
    /// model): once per worker thread, on the thread's first case, and again
    /// after a run on that thread panicked. If it fails, the case that
    /// needed it has its error, and the next case on that thread tries
    /// again. `run`'s result must depend on the case alone, not on what an
    /// earlier run left in the state (see the [module docs](self),
    /// "Deterministic").
    ///
    /// # Errors
    /// [`BatchError`] only if the batch cannot start (no case has run); a
    /// case's failure is in its [`Outcome`].
    pub fn run<C, W, R, FW, FR>(
        &self,
        cases: &[C],
        worker: FW,
        run: FR,
    ) -> Result<Vec<Outcome<R>>, BatchError>
    where
        C: Sync,
        R: Send,
        FW: Fn() -> Result<W, crate::Error> + Sync,
        FR: Fn(&mut W, &C) -> Result<R, crate::Error> + Sync,
    {
        engine::execute(self.threads, self.progress.as_deref(), cases, worker, run)
    }
}
