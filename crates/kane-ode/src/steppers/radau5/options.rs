//! The options of [`Radau5`](super::Radau5): tolerances and step bounds,
//! and the rule for renewing the Jacobian.

use crate::OdeError;
use crate::stepsize::{StepOptions, Tolerances};

/// Options of [`Radau5`](super::Radau5): the tolerances and step bounds every adaptive
/// stepper shares, and when the Jacobian is evaluated anew.
///
/// Defaults: those of [`StepOptions`] (rtol 1e-3, atol 1e-6, Hairer's
/// initial step, here with the third-order error exponent 1/4 as SciPy,
/// `h_min = 0`, `h_max = ∞`) and [`JacobianRefresh::default`] (SciPy's
/// rule: J renewed after a step that needed more than 2 Newton iterations
/// at a contraction rate above 10⁻³).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Radau5Options {
    /// Tolerances and step-size bounds.
    pub step: StepOptions,
    /// When the Jacobian is evaluated anew.
    #[cfg_attr(feature = "serde", serde(default))]
    pub jacobian_refresh: JacobianRefresh,
}

impl Radau5Options {
    /// The defaults with the tolerances `tol`.
    pub fn with_tol(tol: Tolerances) -> Self {
        Self {
            step: StepOptions::with_tol(tol),
            ..Self::default()
        }
    }

    /// These options with the Jacobian refresh rule `refresh`.
    pub fn with_jacobian_refresh(self, refresh: JacobianRefresh) -> Self {
        Self {
            jacobian_refresh: refresh,
            ..self
        }
    }
}

/// When [`Radau5`](super::Radau5) evaluates its Jacobian J anew after an
/// accepted step (it always does at the start, and when the Newton
/// iteration fails with an older J).
///
/// A renewal costs the Jacobian and the two LU decompositions of the
/// iteration matrices (μ/h·I − J), real and complex; a kept J costs Newton
/// iterations once the state has moved on (each iteration 3 evaluations of
/// f and the solves). A finite-difference J costs n evaluations of f and
/// is worth keeping while the iteration converges fast, which SciPy's rule
/// does. A cheap analytic J may be worth renewing after every step that
/// needed a third iteration, `WhenSlow { rate: 0.0 }`, when a fresh one
/// spares later third iterations: on the stiff chain of the
/// work-precision comparison (the exact Jacobian of a multibody model,
/// about 3.3 evaluations of f) it does, 4,412 evaluations at rtol 1e-8
/// against 4,747 with SciPy's rule, for 11 more renewals
/// (`docs/work_precision.md`). The
/// threshold plays the part of RADAU5's `WORK(3)` (Hairer and Wanner: to
/// be increased where Jacobians are costly, negative to renew J after
/// every accepted step, here [`EveryStep`](Self::EveryStep)).
///
/// ```
/// use kane_ode::{
///     Integrator, JacobianRefresh, OdeError, OdeSystem, Output, Radau5, Radau5Options,
///     Tolerances,
/// };
///
/// /// Van der Pol with μ = 1000 and its analytic Jacobian, which it counts.
/// struct VanDerPol(usize);
/// impl OdeSystem for VanDerPol {
///     fn dim(&self) -> usize { 2 }
///     fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
///         d[0] = y[1];
///         d[1] = 1e3 * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
///         Ok(())
///     }
///     fn jacobian(&mut self, _t: f64, y: &[f64], _f: &[f64], jac: &mut [f64],
///                 _work: &mut [f64]) -> Result<(), OdeError> {
///         self.0 += 1;
///         // Column-major.
///         jac.copy_from_slice(&[0.0, 1e3 * (-2.0 * y[0] * y[1] - 1.0), 1.0,
///                               1e3 * (1.0 - y[0] * y[0])]);
///         Ok(())
///     }
/// }
///
/// let tol = Tolerances { rtol: 1e-6, atol: 1e-6.into() };
/// let mut jacobians = Vec::new();
/// for refresh in [JacobianRefresh::default(), JacobianRefresh::EveryStep] {
///     let options = Radau5Options::with_tol(tol.clone()).with_jacobian_refresh(refresh);
///     let mut stepper = Radau5::new(2, options)?;
///     let mut sys = VanDerPol(0);
///     let sol = Integrator::new()
///         .output(Output::Final)
///         .run(&mut sys, &mut stepper, 0.0, &[2.0, 0.0], 3.0)?;
///     assert_eq!(sys.0, sol.stats.jacobian_evaluations);
///     jacobians.push((sys.0, sol.stats.accepted_steps));
/// }
/// // SciPy's rule keeps the Jacobian over many steps; `EveryStep` takes one
/// // at the start and one after each accepted step.
/// assert!(jacobians[0].0 < jacobians[0].1);
/// assert_eq!(jacobians[1].0, jacobians[1].1 + 1);
/// // A negative rate is refused.
/// let bad = Radau5Options::default()
///     .with_jacobian_refresh(JacobianRefresh::WhenSlow { rate: -1.0 });
/// assert!(matches!(Radau5::new(2, bad), Err(OdeError::InvalidJacobianRefresh { .. })));
/// # Ok::<(), OdeError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub enum JacobianRefresh {
    /// After an accepted step that needed more than 2 Newton iterations,
    /// the last at a contraction rate above `rate` (finite, ≥ 0). The
    /// default, `rate: 1e-3`, is SciPy's `Radau`. `rate: 0.0` renews J
    /// after every step that needed a third iteration (its rate is
    /// positive unless the correction vanished); a rate of 1 or more
    /// never renews it after an accepted step (an iteration contracting
    /// that slowly fails, and is retried with a fresh J).
    WhenSlow {
        /// The contraction rate of the last iteration above which J is
        /// renewed.
        rate: f64,
    },
    /// After every accepted step: the iteration matrices are then formed
    /// at every step, and the step size follows the controller without
    /// being held to keep them.
    EveryStep,
}

impl Default for JacobianRefresh {
    /// SciPy's rule, `WhenSlow { rate: 1e-3 }`.
    fn default() -> Self {
        Self::WhenSlow { rate: 1e-3 }
    }
}

impl JacobianRefresh {
    /// Whether an accepted step that took `iterations` Newton iterations,
    /// the last at contraction `rate`, renews J.
    pub(super) fn renews(self, iterations: usize, rate: f64) -> bool {
        match self {
            Self::WhenSlow { rate: threshold } => iterations > 2 && rate > threshold,
            Self::EveryStep => true,
        }
    }

    /// The rule, or [`OdeError::InvalidJacobianRefresh`] for a rate that
    /// is negative, NaN or infinite.
    pub(super) fn validate(self) -> Result<Self, OdeError> {
        match self {
            Self::WhenSlow { rate } if !(rate.is_finite() && rate >= 0.0) => {
                Err(OdeError::InvalidJacobianRefresh { rate })
            }
            _ => Ok(self),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::JacobianRefresh;

    #[test]
    fn renews_after_a_third_iteration_above_the_rate_or_every_step() {
        let scipy = JacobianRefresh::default();
        let any = JacobianRefresh::WhenSlow { rate: 0.0 };
        // (iterations, rate, SciPy's rule, rate 0)
        for (iterations, rate, by_scipy, by_any) in [
            (2, 0.5, false, false),
            (3, 5e-4, false, true),
            (3, 1e-3, false, true),
            (3, 2e-3, true, true),
            (6, 0.9, true, true),
            (3, 0.0, false, false),
            (1, f64::NAN, false, false),
        ] {
            assert_eq!(
                scipy.renews(iterations, rate),
                by_scipy,
                "{iterations} {rate}"
            );
            assert_eq!(any.renews(iterations, rate), by_any, "{iterations} {rate}");
            assert!(JacobianRefresh::EveryStep.renews(iterations, rate));
        }
    }

    #[test]
    fn only_finite_non_negative_rates_are_valid() {
        for rate in [0.0, 1e-3, 1.0, f64::MAX] {
            let r = JacobianRefresh::WhenSlow { rate };
            assert_eq!(r.validate().unwrap(), r);
        }
        for rate in [-1e-300, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                JacobianRefresh::WhenSlow { rate }.validate().is_err(),
                "{rate}"
            );
        }
        let every = JacobianRefresh::EveryStep;
        assert_eq!(every.validate().unwrap(), every);
    }
}
