//! The right-hand side y' = f(t, y).

use super::OdeError;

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
}
