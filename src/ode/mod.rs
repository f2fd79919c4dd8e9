//! ODE layer: placeholder, replaced by the ODE work (issue 3).

/// A first-order system y' = f(t, y).
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dydt` (both of length [`dim`](Self::dim)).
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), crate::Error>;
}
