//! Error tolerances and the scaled norms they define.

use crate::{OdeError, buffer::zeros};

/// Absolute tolerance: one value for all components, or one per component.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AbsTol {
    /// The same absolute tolerance for every component.
    Scalar(f64),
    /// One absolute tolerance per component (length = state dimension).
    PerComponent(Vec<f64>),
}

impl From<f64> for AbsTol {
    fn from(atol: f64) -> Self {
        AbsTol::Scalar(atol)
    }
}

impl From<Vec<f64>> for AbsTol {
    fn from(atol: Vec<f64>) -> Self {
        AbsTol::PerComponent(atol)
    }
}

impl From<&[f64]> for AbsTol {
    fn from(atol: &[f64]) -> Self {
        AbsTol::PerComponent(atol.to_vec())
    }
}

/// Relative and absolute error tolerances.
///
/// A step is accepted when the scaled RMS norm of the local error estimate
/// `err` is at most 1:
///
/// ‖err‖ = sqrt( (1/n) Σ_i ( err_i / (atol_i + rtol · max(|y_i|, |y_new,i|)) )² ).
///
/// Defaults, as MATLAB's `ode45` and SciPy's `solve_ivp`: `rtol = 1e-3`,
/// `atol = 1e-6`.
///
/// Rules, checked when a stepper is created: `rtol` must be finite, positive
/// and below 1 (a relative tolerance of 100 % or more controls nothing);
/// an `rtol` below `100·eps` (about 2.2e-14) is raised to `100·eps`, as
/// SciPy's `solve_ivp` and MATLAB's `ode45` do, because the local error of a
/// step cannot be estimated below round-off (the steppers report the value in
/// force, e.g. [`Dopri5::rtol`](crate::Dopri5::rtol)). Every `atol`
/// entry must be finite and positive.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tolerances {
    /// Relative tolerance (default 1e-3), in (0, 1); below `100·eps` it is
    /// raised to `100·eps`.
    pub rtol: f64,
    /// Absolute tolerance (default 1e-6 for every component), in the units
    /// of each state component. Must be finite and positive.
    pub atol: AbsTol,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-3,
            atol: AbsTol::Scalar(1e-6),
        }
    }
}

impl Tolerances {
    /// The smallest relative tolerance honoured, `100·eps`; smaller values are
    /// raised to it.
    pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;
}

/// Validated tolerances, expanded to one `atol` per component.
#[derive(Debug, Clone)]
pub(crate) struct Weights {
    pub(crate) rtol: f64,
    pub(crate) atol: Vec<f64>,
}

impl Weights {
    /// Checks `tol` for a state of `dim` components (see [`Tolerances`] for
    /// the rules); `what` names the stepper in an allocation error.
    pub(crate) fn new(tol: Tolerances, dim: usize, what: &'static str) -> Result<Self, OdeError> {
        let bad_rtol = |reason| OdeError::InvalidTolerance {
            name: "rtol",
            index: 0,
            value: tol.rtol,
            reason,
        };
        if !(tol.rtol.is_finite() && tol.rtol > 0.0) {
            return Err(bad_rtol("it must be finite and positive"));
        }
        if tol.rtol >= 1.0 {
            return Err(bad_rtol("it must be below 1"));
        }
        let rtol = tol.rtol.max(Tolerances::MIN_RTOL);
        let atol = match tol.atol {
            AbsTol::Scalar(a) => {
                let mut v = zeros(what, dim, 1)?;
                v.fill(a);
                v
            }
            AbsTol::PerComponent(v) => {
                if v.len() != dim {
                    return Err(OdeError::StateLength {
                        what: "atol",
                        expected: dim,
                        found: v.len(),
                    });
                }
                v
            }
        };
        if let Some(i) = atol.iter().position(|a| !(a.is_finite() && *a > 0.0)) {
            return Err(OdeError::InvalidTolerance {
                name: "atol",
                index: i,
                value: atol[i],
                reason: "it must be finite and positive",
            });
        }
        Ok(Self { rtol, atol })
    }

    /// Scaled RMS norm of `v` with weights atol_i + rtol·|y_i| (0 for an
    /// empty state).
    pub(crate) fn rms_norm(&self, v: &[f64], y: &[f64]) -> f64 {
        if v.is_empty() {
            return 0.0;
        }
        let s: f64 = v
            .iter()
            .zip(y)
            .zip(&self.atol)
            .map(|((v, y), a)| {
                let r = v / (a + self.rtol * y.abs());
                r * r
            })
            .sum();
        (s / v.len() as f64).sqrt()
    }

    /// The scale atol_i + rtol·max(|y_i|, |y_new,i|) of the error norm.
    #[inline(always)]
    pub(crate) fn scale(&self, i: usize, y: f64, y_new: f64) -> f64 {
        self.atol[i] + self.rtol * y.abs().max(y_new.abs())
    }

    /// Scaled RMS norm of a local error estimate whose component i is
    /// `err(i)`, over `y.len()` components (0 for an empty state).
    #[inline(always)]
    pub(crate) fn rms_error(&self, y: &[f64], y_new: &[f64], err: impl Fn(usize) -> f64) -> f64 {
        let n = y.len();
        if n == 0 {
            return 0.0;
        }
        // Cut to one length, so that the loop has no bounds checks.
        let (y_new, atol) = (&y_new[..n], &self.atol[..n]);
        let mut s = 0.0;
        for i in 0..n {
            // `scale(i, y[i], y_new[i])`, written out on the cut slices.
            let r = err(i) / (atol[i] + self.rtol * y[i].abs().max(y_new[i].abs()));
            s += r * r;
        }
        (s / n as f64).sqrt()
    }
}
