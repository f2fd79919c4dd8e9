//! The tolerances and step-size bounds every adaptive stepper shares.

use super::Weights;
use crate::{OdeError, Tolerances};

/// Tolerances and step-size bounds of an adaptive stepper, one struct for
/// all of them: the `step` field of [`Dopri5Options`](crate::Dopri5Options),
/// [`Dop853Options`](crate::Dop853Options) and
/// [`Radau5Options`](crate::Radau5Options). The settings that differ
/// between methods (the step-size controller, the landing on `t_end`) are
/// fields of those options beside it. ([`Ode45`](crate::Ode45) keeps
/// MATLAB's `odeset` names and defaults in its own
/// [`Ode45Options`](crate::Ode45Options).)
///
/// Defaults: tolerances of [`Tolerances::default`] (rtol 1e-3, atol 1e-6),
/// automatic initial step (Hairer's heuristic), `h_min = 0` (only the
/// stepper's round-off floor, about 10 ulp of t, applies), `h_max = ∞` (as
/// SciPy; MATLAB's `ode45` uses a tenth of the span, set `h_max` for that).
///
/// Rules, checked when a stepper is created: those of [`Tolerances`];
/// `h_init`, if given, finite and positive ([`OdeError::InvalidStepSize`]);
/// `h_min` finite and at least 0; `h_max` positive (it may be infinite);
/// `h_min ≤ h_max` ([`OdeError::StepBounds`]).
///
/// ```
/// use kane_ode::{Dopri5Options, StepOptions, Tolerances};
///
/// let tol = Tolerances { rtol: 1e-8, atol: 1e-10.into() };
/// let opts = Dopri5Options {
///     step: StepOptions { tol: tol.clone(), h_max: 0.1, ..Default::default() },
///     ..Default::default()
/// };
/// assert_eq!(opts.step.h_max, 0.1);
/// // Only the tolerances changed:
/// assert_eq!(Dopri5Options::with_tol(tol.clone()).step, StepOptions::with_tol(tol));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepOptions {
    /// Error tolerances.
    pub tol: Tolerances,
    /// First step size (positive; its sign follows the direction of
    /// integration). `None` chooses it automatically.
    pub h_init: Option<f64>,
    /// Smallest step size the stepper may ask for (≥ 0); a step that would
    /// have to shrink below it ends the integration with
    /// [`OdeError::StepSizeTooSmall`] (with [`Radau5`](crate::Radau5),
    /// [`OdeError::NewtonFailure`] when failed Newton iterations shrank it).
    /// The last step, shortened to land on `t_end`, is exempt.
    pub h_min: f64,
    /// Largest step size (> 0, may be infinite).
    #[cfg_attr(feature = "serde", serde(with = "super::serde_unbounded"))]
    pub h_max: f64,
}

impl Default for StepOptions {
    fn default() -> Self {
        Self {
            tol: Tolerances::default(),
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
        }
    }
}

impl StepOptions {
    /// The defaults with the tolerances `tol`.
    pub fn with_tol(tol: Tolerances) -> Self {
        Self {
            tol,
            ..Self::default()
        }
    }

    /// Checks the options for a state of `dim` components (`what` names the
    /// stepper in an allocation error): the tolerances first, then `h_init`,
    /// `h_min`, `h_max` and their order.
    pub(crate) fn validate(self, dim: usize, what: &'static str) -> Result<StepBounds, OdeError> {
        let StepOptions {
            tol,
            h_init,
            h_min,
            h_max,
        } = self;
        let weights = Weights::new(tol, dim, what)?;
        if let Some(h) = h_init
            && !(h.is_finite() && h > 0.0)
        {
            return Err(OdeError::InvalidStepSize {
                name: "h_init",
                value: h,
            });
        }
        if !(h_min.is_finite() && h_min >= 0.0) {
            return Err(OdeError::InvalidStepSize {
                name: "h_min",
                value: h_min,
            });
        }
        if h_max.is_nan() || h_max <= 0.0 {
            return Err(OdeError::InvalidStepSize {
                name: "h_max",
                value: h_max,
            });
        }
        if h_min > h_max {
            return Err(OdeError::StepBounds { h_min, h_max });
        }
        Ok(StepBounds {
            weights,
            h_init,
            h_min,
            h_max,
        })
    }
}

/// Validated [`StepOptions`]: the error weights and the step bounds.
#[derive(Debug, Clone)]
pub(crate) struct StepBounds {
    pub(crate) weights: Weights,
    pub(crate) h_init: Option<f64>,
    pub(crate) h_min: f64,
    pub(crate) h_max: f64,
}
