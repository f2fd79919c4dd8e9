//! Continuous extensions of one step, in a form that can be stored and
//! evaluated after the stepper has moved on.
//!
//! The steppers' own [`Stepper::dense_output`](super::Stepper::dense_output)
//! evaluates through the same code, so a stored
//! [`DenseOutput`](super::DenseOutput) returns bit for bit what the stepper
//! returned during the run.

use super::{OdeError, buffer::check_len};

/// The form of a continuous extension, which fixes the layout of
/// [`Interpolant::coefficients`] (`dim` values per vector, vectors one after
/// another). With θ = (t − t_start)/h:
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InterpolantKind {
    /// DOPRI5's fourth-order extension, 5 vectors r₀..r₄ (Hairer's `contd5`):
    /// y(θ) = r₀ + θ (r₁ + (1−θ) (r₂ + θ (r₃ + (1−θ) r₄))).
    Dopri5,
    /// DOP853's seventh-order extension, 8 vectors r₀..r₇ (Hairer's
    /// `contd8`): y(θ) = r₀ + θ (r₁ + (1−θ) (r₂ + θ (r₃ + (1−θ) p))),
    /// p = r₄ + θ (r₅ + (1−θ) (r₆ + θ r₇)).
    Dop853,
    /// MATLAB's `ntrp45` for `ode45`, 5 vectors y₀, r₁..r₄:
    /// y(θ) = y₀ + θ (r₁ + θ (r₂ + θ (r₃ + θ r₄))), r_m = h Σ_j BI_jm k_j
    /// ([`Ode45`](super::Ode45)).
    Ntrp45,
    /// Cubic Hermite interpolation through (y, f) at both ends, 4 vectors
    /// y₀, f₀, y₁, f₁ (third order; [`Rk4`](super::Rk4)).
    Hermite,
    /// The collocation polynomial of a Radau IIA step ([`Radau5`](super::Radau5)),
    /// 4 vectors y₀, q₁, q₂, q₃: y(θ) = y₀ + θ (q₁ + θ (q₂ + θ q₃)).
    Radau5,
}

impl InterpolantKind {
    /// Number of coefficient vectors of `dim` values.
    pub fn vectors(self) -> usize {
        match self {
            InterpolantKind::Dopri5 | InterpolantKind::Ntrp45 => 5,
            InterpolantKind::Dop853 => 8,
            InterpolantKind::Hermite | InterpolantKind::Radau5 => 4,
        }
    }
}

/// The continuous extension of one accepted step from `t_start` to
/// `t_start + h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolant<'a> {
    /// Start time of the step.
    pub t_start: f64,
    /// Signed step size (non-zero).
    pub h: f64,
    /// The form of the extension.
    pub kind: InterpolantKind,
    /// `kind.vectors()` vectors of the state's dimension, one after another.
    pub coefficients: &'a [f64],
}

impl Interpolant<'_> {
    /// State dimension.
    pub fn dim(&self) -> usize {
        self.coefficients.len() / self.kind.vectors()
    }

    /// Writes y(t) into `out` (of length [`dim`](Self::dim)). `t` is meant to
    /// lie in the step; outside it the polynomial is extrapolated.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        check_len("dense output", self.dim(), out.len())?;
        eval_into(self.kind, self.t_start, self.h, self.coefficients, t, out);
        Ok(())
    }
}

/// y(t) of the extension `kind` with coefficients `c` (lengths checked by
/// the caller: `c.len() == kind.vectors() * out.len()`).
#[inline]
pub(crate) fn eval_into(
    kind: InterpolantKind,
    t_start: f64,
    h: f64,
    c: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let n = out.len();
    debug_assert_eq!(c.len(), kind.vectors() * n);
    match kind {
        InterpolantKind::Dopri5 => {
            let theta = (t - t_start) / h;
            let theta1 = 1.0 - theta;
            for (i, o) in out.iter_mut().enumerate() {
                *o = c[i]
                    + theta
                        * (c[n + i]
                            + theta1
                                * (c[2 * n + i] + theta * (c[3 * n + i] + theta1 * c[4 * n + i])));
            }
        }
        InterpolantKind::Ntrp45 => {
            let s = (t - t_start) / h;
            for (i, o) in out.iter_mut().enumerate() {
                *o = c[i]
                    + s * (c[n + i] + s * (c[2 * n + i] + s * (c[3 * n + i] + s * c[4 * n + i])));
            }
        }
        InterpolantKind::Dop853 => {
            let s = (t - t_start) / h;
            let s1 = 1.0 - s;
            for (i, o) in out.iter_mut().enumerate() {
                let p = c[4 * n + i] + s * (c[5 * n + i] + s1 * (c[6 * n + i] + s * c[7 * n + i]));
                *o = c[i] + s * (c[n + i] + s1 * (c[2 * n + i] + s * (c[3 * n + i] + s1 * p)));
            }
        }
        InterpolantKind::Radau5 => {
            let s = (t - t_start) / h;
            for (i, o) in out.iter_mut().enumerate() {
                *o = c[i] + s * (c[n + i] + s * (c[2 * n + i] + s * c[3 * n + i]));
            }
        }
        InterpolantKind::Hermite => {
            let s = (t - t_start) / h;
            let s1 = s - 1.0;
            // Cubic Hermite basis functions.
            let h00 = (1.0 + 2.0 * s) * s1 * s1;
            let h10 = s * s1 * s1;
            let h01 = s * s * (3.0 - 2.0 * s);
            let h11 = s * s * s1;
            for (i, o) in out.iter_mut().enumerate() {
                *o = h00 * c[i] + h10 * h * c[n + i] + h01 * c[2 * n + i] + h11 * h * c[3 * n + i];
            }
        }
    }
}
