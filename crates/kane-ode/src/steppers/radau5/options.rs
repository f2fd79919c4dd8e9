//! The options of [`Radau5`](super::Radau5): tolerances and step bounds,
//! the rule for renewing the Jacobian and the Newton convergence test.

use crate::OdeError;
use crate::stepsize::{StepOptions, Tolerances};

/// Options of [`Radau5`](super::Radau5): the tolerances and step bounds every adaptive
/// stepper shares, when the Jacobian is evaluated anew, and when the
/// Newton iteration has converged.
///
/// Defaults: those of [`StepOptions`] (rtol 1e-3, atol 1e-6, Hairer's
/// initial step, here with the third-order error exponent 1/4 as SciPy,
/// `h_min = 0`, `h_max = ∞`), [`JacobianRefresh::default`] (SciPy's
/// rule: J renewed after a step that needed more than 2 Newton iterations
/// at a contraction rate above 10⁻³) and [`NewtonConvergence::Scipy`] (at
/// least two iterations per step), so that a default run takes SciPy's
/// steps.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Radau5Options {
    /// Tolerances and step-size bounds.
    pub step: StepOptions,
    /// When the Jacobian is evaluated anew.
    #[cfg_attr(feature = "serde", serde(default))]
    pub jacobian_refresh: JacobianRefresh,
    /// When the simplified Newton iteration has converged.
    #[cfg_attr(feature = "serde", serde(default))]
    pub newton_convergence: NewtonConvergence,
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

    /// These options with the Newton convergence test `test`.
    pub fn with_newton_convergence(self, test: NewtonConvergence) -> Self {
        Self {
            newton_convergence: test,
            ..self
        }
    }
}

/// When [`Radau5`](super::Radau5)'s simplified Newton iteration for the
/// stages has converged.
///
/// With ‖ΔW_k‖ the scaled norm of the k-th correction (k from 0), the
/// rate θ_k = ‖ΔW_k‖ / ‖ΔW_{k−1}‖ and the tolerance η of the module
/// docs, both tests stop at iteration k ≥ 1 when θ_k / (1 − θ_k) ·
/// ‖ΔW_k‖ < η, the error left after a contraction θ_k. They differ at
/// the first iteration, which has no rate of its own:
///
/// - [`Scipy`](Self::Scipy) (the default, SciPy's `Radau`): it does not
///   stop there unless the correction vanished, so every step costs at
///   least two iterations (6 evaluations of f, and 1 at the new point).
/// - [`HairerWanner`](Self::HairerWanner) (Hairer and Wanner's RADAU5,
///   *Solving ODEs II*, §IV.8, its `FACCON`): it stops when
///   c₀ ‖ΔW₀‖ ≤ η, with c₀ = max(c, eps)^0.8 and c = θ/(1 − θ) the factor
///   of the last iteration that measured a rate (1 at the start and after
///   a change of state). The power 0.8 raises a small c at every attempt
///   that does not measure a rate, so a rate gone stale is measured again
///   within a few steps.
///
/// Where the iteration contracts fast, as with a fresh Jacobian, one
/// iteration then suffices. On the stiff chain of the work-precision
/// comparison (`docs/work_precision.md`, means over 32 initial states)
/// the Hairer–Wanner test takes fewer evaluations than SciPy's with the
/// exact Jacobian at every rtol from 1e-4 to 1e-12 (0.06-10 %, most at the
/// loosest and the tightest), with differences 0.2-6.5 % fewer except at
/// 1e-8 (0.07 % more) and 1e-10 (level); it is what lets a cheap exact
/// Jacobian, renewed often
/// ([`JacobianRefresh::WhenSlow`] with `rate: 0.0`), pay at tight
/// tolerances, where SciPy's test holds every step at two iterations
/// however fast they contract.
///
/// The price: a step that stops after one iteration keeps a Newton error
/// up to η in the scaled norm, where a second iteration would have cut it
/// by its rate, and η grows as 10 eps / rtol at tight tolerances (0.022 at
/// rtol 1e-13). Where errors are amplified along the solution and not
/// damped, that shows: on the Arenstorf orbit (non-stiff) with
/// differences, Radau5 ends 3.1e-10 from the reference at rtol 1e-11
/// (SciPy's test 9.5e-10), but 9.2e-10 at 3e-12 (7.4e-10), 4.5e-8 at
/// 1e-12 (1.1e-10) and 1.4e-6 at 1e-13 (5.8e-10). Prefer it for stiff,
/// damped problems; the default stays SciPy's.
///
/// ```
/// use kane_ode::{FnSystem, Integrator, NewtonConvergence, Output, Radau5, Radau5Options,
///                Tolerances};
///
/// // Van der Pol, μ = 1000, from its limit cycle's neighbourhood.
/// let vdp = |_t: f64, y: &[f64], d: &mut [f64]| {
///     d[0] = y[1];
///     d[1] = 1e3 * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
/// };
/// let tol = Tolerances { rtol: 1e-6, atol: 1e-6.into() };
/// let mut runs = Vec::new();
/// for test in [NewtonConvergence::Scipy, NewtonConvergence::HairerWanner] {
///     let options = Radau5Options::with_tol(tol.clone()).with_newton_convergence(test);
///     let mut stepper = Radau5::new(2, options)?;
///     let sol = Integrator::new()
///         .output(Output::Final)
///         .run(&mut FnSystem::new(2, vdp), &mut stepper, 0.0, &[2.0, 0.0], 3.0)?;
///     runs.push(sol);
/// }
/// // SciPy's test: at least 2 iterations of 3 evaluations per attempt.
/// let s = &runs[0].stats;
/// assert!(s.rhs_evaluations >= 6 * (s.accepted_steps + s.rejected_steps));
/// // Hairer and Wanner's: fewer evaluations, the same solution to the
/// // tolerance asked for.
/// assert!(runs[1].stats.rhs_evaluations < s.rhs_evaluations);
/// let (a, b) = (&runs[0].y_final, &runs[1].y_final);
/// assert!((a[0] - b[0]).abs() < 1e-4 * (1.0 + a[0].abs()));
/// # Ok::<(), kane_ode::OdeError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NewtonConvergence {
    /// From the second iteration on (SciPy's `Radau`).
    #[default]
    Scipy,
    /// From the first iteration on, with the previous contraction factor
    /// raised to the power 0.8 (Hairer and Wanner's RADAU5).
    HairerWanner,
}

impl NewtonConvergence {
    /// The factor c₀ the first iteration's correction is multiplied by in
    /// the test, from the factor `c` carried over, or `None` if the first
    /// iteration does not end the iteration (SciPy's test).
    pub(super) fn first_iteration_factor(self, c: f64) -> Option<f64> {
        match self {
            Self::Scipy => None,
            Self::HairerWanner => Some(c.max(f64::EPSILON).powf(0.8)),
        }
    }

    /// Whether the last step, cut to land on `t_end`, factors its iteration
    /// matrices anew. SciPy's test keeps the factors of the longer step (as
    /// SciPy does: a simplified Newton iteration, its rate measured in this
    /// step, that fails and renews them if they no longer contract).
    /// Hairer and Wanner's refactors, as RADAU5 does: its first iteration
    /// may end on a rate measured with the factors of the longer step.
    pub(super) fn refactors_cut_step(self) -> bool {
        match self {
            Self::Scipy => false,
            Self::HairerWanner => true,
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
/// against 4,747 with SciPy's rule, for 11 more renewals (measured under
/// SciPy's Newton test when the rule was added; with
/// [`NewtonConvergence::HairerWanner`] a fresh J also lets more steps stop
/// after one iteration: 4,342 evaluations at 1e-8 against 4,843 with
/// differences, `docs/work_precision.md`). The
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
    use super::{JacobianRefresh, NewtonConvergence};

    #[test]
    fn the_first_iteration_factor_is_the_carried_one_to_the_power_0_8() {
        let hw = NewtonConvergence::HairerWanner;
        assert_eq!(NewtonConvergence::Scipy.first_iteration_factor(0.5), None);
        assert_eq!(hw.first_iteration_factor(1.0), Some(1.0));
        let c0 = hw.first_iteration_factor(1e-10).unwrap();
        assert!((c0 / 1e-8 - 1.0).abs() < 1e-12, "{c0}");
        // A vanished rate counts as eps, so the factor still grows.
        let floor = hw.first_iteration_factor(0.0).unwrap();
        assert_eq!(floor, f64::EPSILON.powf(0.8));
        assert!(hw.first_iteration_factor(floor).unwrap() > floor);
    }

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
