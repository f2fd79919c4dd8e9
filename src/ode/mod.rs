//! Pluggable ODE integration for first-order systems y' = f(t, y).
//!
//! The layer has four parts, none of which knows about multibody models:
//!
//! * [`OdeSystem`]: the right-hand side, written into a caller's buffer so that
//!   no call allocates. States are slices (`&[f64]`), so `Vec<f64>`,
//!   `nalgebra::DVector::as_slice` and `nalgebra::SVector::as_slice` all work.
//! * [`Stepper`]: one method (`step`) advances the state by one accepted step;
//!   optional methods give dense output and react to a modified state. The
//!   built-in steppers are [`Rk4`] (classical fourth order, fixed step) and
//!   [`Rk45`] (Dormand–Prince 5(4), FSAL, PI step-size control, DOPRI5 dense
//!   output).
//! * [`Integrator`]: the driver used with every stepper. It validates the
//!   input, records output ([`Output`]: every step, requested times, a uniform
//!   interval, or only the final state), runs a post-step hook ([`PostStep`]),
//!   locates events ([`Event`]) on the dense output, and counts [`Stats`].
//! * [`Solution`]: the recorded output, the final state, the events hit and
//!   the reason the integration ended ([`Termination`]).
//!
//! Integration backwards in time (`t_end < t0`) works everywhere.
//!
//! # Example
//!
//! Integrate y' = -y from y(0) = 1 to t = 2 with the default tolerances
//! (rtol = 1e-3, atol = 1e-6) and compare with the exact solution e^{-t}:
//!
//! ```
//! use kane::ode::{FnSystem, Integrator, Output, Rk45, Rk45Options};
//!
//! let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = -y[0]);
//! let mut stepper = Rk45::new(1, Rk45Options::default())?;
//! let sol = Integrator::new()
//!     .output(Output::Times(vec![0.5, 1.0, 2.0]))
//!     .run(&mut sys, &mut stepper, 0.0, &[1.0], 2.0)?;
//! assert_eq!(sol.t, [0.5, 1.0, 2.0]);
//! for (t, y) in sol.iter() {
//!     // rtol = 1e-3 controls the local error per step; on this contractive
//!     // problem the global error stays at the same order.
//!     assert!((y[0] - (-t).exp()).abs() < 1e-3 * (-t).exp());
//! }
//! assert_eq!(sol.t_final, 2.0);
//! # Ok::<(), kane::Error>(())
//! ```

mod driver;
mod rk4;
pub mod rk45;

pub use driver::{Direction, Event, EventHit, Integrator, Output, PostStep, Solution, Termination};
pub use rk4::{Rk4, Rk4Step};
pub use rk45::{AbsTol, PiController, Rk45, Rk45Options, Tolerances};

/// A first-order system y' = f(t, y).
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dydt` (both of length [`dim`](Self::dim)).
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), crate::Error>;
}

/// An [`OdeSystem`] made of a closure `f(t, y, dydt)` that cannot fail.
///
/// Handy for small systems and tests; implement [`OdeSystem`] directly for a
/// right-hand side that can fail.
#[derive(Debug, Clone)]
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F> FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    /// Wraps `f`, which writes f(t, y) into its third argument, as a system
    /// of `dim` components.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F> OdeSystem for FnSystem<F>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), crate::Error> {
        (self.f)(t, y, dydt);
        Ok(())
    }
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected step attempts (error estimate too large, or a non-finite
    /// stage).
    pub rejected_steps: usize,
    /// Evaluations of the right-hand side f(t, y), including those of the
    /// initial-step heuristic and of recomputations after a state change.
    pub rhs_evaluations: usize,
}

/// A one-step method, pluggable into [`Integrator`].
///
/// The driver owns the time `t` and the state `y`; the stepper owns its stage
/// buffers (sized once, at construction) and whatever it caches between
/// steps (the FSAL derivative, the dense-output coefficients). Only
/// [`step`](Self::step) is required.
///
/// Contract, as the driver calls it: [`init`](Self::init) once, then
/// [`step`](Self::step) repeatedly, each time with the `t` it returned last
/// and the `y` it left; if the state is changed between two steps in a way
/// that changes f (the post-step hook returned
/// [`PostStep::Modified`]),
/// [`state_modified`](Self::state_modified) is called first. After
/// [`PostStep::Projected`] the state changed
/// but f(t, y) did not, and `step` is called without it: a cached derivative
/// stays in use.
pub trait Stepper {
    /// Prepares an integration from `(t0, y0)` towards `t_end` (either side of
    /// `t0`): checks the state length, evaluates and caches f(t0, y0) if the
    /// method uses it, picks the first step size. The default does nothing.
    fn init<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), crate::Error> {
        let _ = (sys, t0, y0, t_end);
        Ok(())
    }

    /// Advances `y` from `t` by one accepted step towards `t_end`, and returns
    /// the new time, which must lie in `(t, t_end]` (or `[t_end, t)` backwards).
    /// Rejected attempts are counted in `stats.rejected_steps`; the driver
    /// counts accepted steps and right-hand side evaluations itself.
    fn step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, crate::Error>;

    /// Writes the dense-output (continuous extension) value at time `t` of the
    /// last accepted step into `out`. `t` is meant to lie within that step.
    /// The default reports [`Error::DenseOutputUnavailable`](crate::Error::DenseOutputUnavailable).
    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), crate::Error> {
        let _ = (t, out);
        Err(crate::Error::DenseOutputUnavailable)
    }

    /// Tells the stepper that the state at `t` was changed to `y` after the
    /// last step, so that anything it cached from the old state (such as an
    /// FSAL derivative) must be recomputed. The default does nothing, which
    /// is right for a stepper that caches nothing.
    fn state_modified<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), crate::Error> {
        let _ = (sys, t, y);
        Ok(())
    }
}

/// Evaluates f and reports the first non-finite component.
pub(crate) fn eval_checked<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    dydt: &mut [f64],
) -> Result<Option<(usize, f64)>, crate::Error> {
    sys.rhs(t, y, dydt)?;
    Ok(first_non_finite(dydt))
}

/// A zero vector of `factor · dim` entries, or [`Error::DimensionTooLarge`](crate::Error::DimensionTooLarge)
/// if that size overflows or cannot be allocated (instead of a panic or an
/// abort).
pub(crate) fn zeros(
    what: &'static str,
    dim: usize,
    factor: usize,
) -> Result<Vec<f64>, crate::Error> {
    let err = || crate::Error::DimensionTooLarge { what, dim };
    let len = dim.checked_mul(factor).ok_or_else(err)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| err())?;
    v.resize(len, 0.0);
    Ok(v)
}

/// Index and value of the first NaN or infinite entry.
pub(crate) fn first_non_finite(v: &[f64]) -> Option<(usize, f64)> {
    v.iter().position(|x| !x.is_finite()).map(|i| (i, v[i]))
}
