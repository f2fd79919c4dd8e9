//! The right-hand side y' = f(t, y).

use super::OdeError;
use super::num_jac::finite_difference_jacobian;

/// A first-order system y' = f(t, y).
///
/// The trait is object safe: steppers take `&mut dyn OdeSystem`.
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;

    /// Writes f(t, y) into `dydt` (both of length [`dim`](Self::dim)).
    ///
    /// A failure of the system itself is returned as
    /// [`OdeError::System`] (see [`OdeError::system`]); the integration ends
    /// with it, unchanged. (`kane::Error` converts into it with `?`, and back
    /// again, so a multibody evaluation error reaches the caller as itself.)
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError>;

    /// Checks the initial state before an integration starts:
    /// [`Integrator::run`](super::Integrator::run) calls it once with
    /// `(t0, y0)` (after its own checks of the span and of `y0`'s length and
    /// finiteness) and ends with its error, before any step. The default
    /// accepts every state; a system with invariants the equations only
    /// preserve (a constrained system started off its constraints would
    /// integrate an open loop) refuses the states that violate them.
    fn check_initial_state(&mut self, t0: f64, y0: &[f64]) -> Result<(), OdeError> {
        let _ = (t0, y0);
        Ok(())
    }

    /// Writes the Jacobian ∂f/∂y at (t, y) into `jac`, column-major
    /// (`jac[i + j·n]` = ∂f_i/∂y_j, n = [`dim`](Self::dim)); `f` holds
    /// f(t, y). Used by the implicit stepper [`Radau5`](super::Radau5).
    ///
    /// The default is [`finite_difference_jacobian`]: forward differences
    /// of [`rhs`](Self::rhs), one evaluation per column plus one per column
    /// whose difference is mostly round-off, with increments chosen from
    /// the scale of y, f and atol and adapted from call to call (Salane's
    /// method, as SciPy's `num_jac`). `work` (5n values) is owned by the
    /// stepper and kept across calls: it holds the per-column increment
    /// factors, the thresholds (atol) and scratch, so the default
    /// allocates nothing. Override it with an analytic Jacobian where one
    /// is at hand: it is cheaper and exact (an override may ignore `work`).
    /// An error of `rhs` ends the integration with it.
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        finite_difference_jacobian(self, t, y, f, jac, work)
    }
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
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        (self.f)(t, y, dydt);
        Ok(())
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for &mut S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        (**self).rhs(t, y, dydt)
    }
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        (**self).jacobian(t, y, f, jac, work)
    }
}
