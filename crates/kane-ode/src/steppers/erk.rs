//! The adaptive loop shared by the explicit embedded Runge–Kutta steppers:
//! stages from a [`Tableau`], the error norm of the tolerances, the PI
//! controller, the initial step, landing on `t_end`, and the treatment of
//! non-finite stages. A stepper adds its tableau, its error estimate (if it
//! is not h Σ e_i k_i) and its dense output.

// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::combine::{combine, combine_stages, stage_slices};
use crate::buffer::{check_len, eval_checked, first_non_finite, zeros};
use crate::stepsize::{
    Landing, PiController, PiState, StepBounds, StepOptions, Weights, hairer_initial_step,
};
use crate::tableau::Tableau;
use crate::{OdeError, OdeSystem, Stats};

/// Consecutive trial steps with a non-finite stage tolerated before giving up.
const MAX_NON_FINITE_RETRIES: usize = 12;

/// A method for [`ErkCore`]: its tableau, as a constant, so that the stage
/// loops see the coefficients at compile time.
pub(crate) trait ErkMethod<const S: usize> {
    /// The dense-output coefficients' type.
    type Dense: 'static;
    /// The tableau.
    const TABLEAU: Tableau<S, Self::Dense>;
}

/// State and buffers of an adaptive explicit Runge–Kutta stepper with `S`
/// stages.
#[derive(Debug, Clone)]
pub(crate) struct ErkCore<const S: usize> {
    pub(crate) dim: usize,
    pub(crate) weights: Weights,
    h_init: Option<f64>,
    h_min: f64,
    pub(crate) h_max: f64,
    ctrl: PiState,
    landing: Landing,
    /// Step-size exponent 1/(q+1) of the error estimate (initial step).
    error_exponent: f64,
    /// Stages k_1..k_S, contiguous, `dim` each.
    pub(crate) k: Vec<f64>,
    pub(crate) y_stage: Vec<f64>,
    pub(crate) y_new: Vec<f64>,
    /// Signed size of the next step attempt.
    pub(crate) h: f64,
    f_valid: bool,
    pub(crate) initialized: bool,
}

impl<const S: usize> ErkCore<S> {
    /// Validates the options and allocates the buffers; `name` names the
    /// stepper in errors. The controller's α is `error_exponent −
    /// beta_weight · β`.
    pub(crate) fn new(
        name: &'static str,
        dim: usize,
        step: StepOptions,
        controller: PiController,
        landing: Landing,
        error_exponent: f64,
        beta_weight: f64,
    ) -> Result<Self, OdeError> {
        let StepBounds {
            weights,
            h_init,
            h_min,
            h_max,
        } = step.validate(dim, name)?;
        controller.validate()?;
        if let Some(factor) = landing.invalid_factor() {
            return Err(OdeError::InvalidController {
                name: "landing factor",
                value: factor,
                reason: "must be finite and at least 1",
            });
        }
        Ok(Self {
            dim,
            weights,
            h_init,
            h_min,
            h_max,
            ctrl: PiState::new(controller, error_exponent, beta_weight),
            landing,
            error_exponent,
            k: zeros(name, dim, S)?,
            y_stage: zeros(name, dim, 1)?,
            y_new: zeros(name, dim, 1)?,
            h: 0.0,
            f_valid: false,
            initialized: false,
        })
    }

    pub(crate) fn check_len(&self, what: &'static str, len: usize) -> Result<(), OdeError> {
        check_len(what, self.dim, len)
    }

    /// Evaluates k_1 = f(t, y), failing at `t` if it is not finite.
    pub(crate) fn eval_k1(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        let n = self.dim;
        if let Some((index, value)) = eval_checked(sys, t, y, &mut self.k[..n])? {
            return Err(OdeError::NonFiniteDerivative { t, index, value });
        }
        self.f_valid = true;
        Ok(())
    }

    /// The unsigned initial step, with k_1 = f(t0, y0) in place (k_2 and
    /// `y_stage` serve as scratch).
    fn initial_step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<f64, OdeError> {
        let n = self.dim;
        let (k1, rest) = self.k.split_at_mut(n);
        hairer_initial_step(
            sys,
            &self.weights,
            t0,
            y0,
            t_end,
            k1,
            &mut rest[..n],
            &mut self.y_stage,
            self.h_init,
            self.h_max,
            self.error_exponent,
        )
    }

    /// Starts an integration: f(t0, y0), the initial step, a fresh controller.
    pub(crate) fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.check_len("y0", y0.len())?;
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        self.eval_k1(sys, t0, y0)?;
        self.h = dir * self.initial_step(sys, t0, y0, t_end)?;
        self.ctrl.reset();
        self.initialized = true;
        Ok(())
    }

    /// Evaluates k_1 = f(t, y) unless the cached one (FSAL) is valid.
    pub(crate) fn ensure_k1(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        if !self.f_valid {
            self.eval_k1(sys, t, y)?;
        }
        Ok(())
    }

    /// The state changed after the last step: the cached FSAL derivative
    /// belongs to the old one.
    pub(crate) fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        self.check_len("y", y.len())?;
        self.eval_k1(sys, t, y)
    }

    /// The standard error norm ‖h Σ e_i k_i‖ of the trial in `k`, `y_new`.
    /// The error vector is formed in `y_stage`, free after the trial.
    #[inline(always)]
    pub(crate) fn standard_error<M: ErkMethod<S>>(&mut self, y: &[f64], h: f64) -> f64 {
        let n = self.dim;
        let ks = stage_slices::<S>(&self.k, n);
        let e: &'static [f64; S] = const { &M::TABLEAU.e };
        combine_stages(&mut self.y_stage, None, h, e, ks, n);
        let err = &self.y_stage[..n];
        self.weights
            .rms_error(&y[..n], &self.y_new[..n], |i| err[i])
    }

    /// One trial step of signed size `h` from (t, y) to `t_new`; leaves the
    /// stages in `k` and the new solution in `y_new`.
    #[inline(always)]
    pub(crate) fn trial<M: ErkMethod<S>>(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        t_new: f64,
    ) -> Result<Option<(f64, usize, f64)>, OdeError> {
        let n = self.dim;
        // References to statics: `&M::TABLEAU` of a generic constant would
        // copy the whole tableau onto the stack on every call.
        let a: &'static [[f64; S]; S] = const { &M::TABLEAU.a };
        let b: &'static [f64; S] = const { &M::TABLEAU.b };
        let c: &'static [f64; S] = const { &M::TABLEAU.c };
        let fsal = M::TABLEAU.fsal;
        for s in 1..S {
            let (done, rest) = self.k.split_at_mut(s * n);
            let last = fsal && s == S - 1;
            let target = if last {
                &mut self.y_new
            } else {
                &mut self.y_stage
            };
            combine(target, Some(y), h, &a[s][..s], done, n);
            // c = 1: evaluate exactly at t_new (which may be t_end).
            let ts = if c[s] == 1.0 { t_new } else { t + c[s] * h };
            let ys = if last { &self.y_new } else { &self.y_stage };
            if let Some((index, value)) = eval_checked(sys, ts, ys, &mut rest[..n])? {
                return Ok(Some((ts, index, value)));
            }
        }
        if !fsal {
            let ks = stage_slices::<S>(&self.k, n);
            combine_stages(&mut self.y_new, Some(y), h, b, ks, n);
        }
        if let Some((index, value)) = first_non_finite(&self.y_new) {
            return Ok(Some((t_new, index, value)));
        }
        Ok(None)
    }

    /// Advances `y` from `t` by one accepted step towards `t_end` and returns
    /// the new time. `error_norm(core, y, h)` measures the trial in `k` and
    /// `y_new`; `accepted(sys, core, t, y, h)` runs on the accepted step
    /// before the FSAL shift and before `y` is overwritten (dense output).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn step<M: ErkMethod<S>>(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
        error_norm: impl Fn(&mut Self, &[f64], f64) -> f64,
        mut accepted: impl FnMut(&mut dyn OdeSystem, &Self, f64, &[f64], f64) -> Result<(), OdeError>,
    ) -> Result<f64, OdeError> {
        if !self.f_valid {
            self.eval_k1(sys, t, y)?;
        }
        let r = t_end - t;
        if r == 0.0 {
            return Ok(t);
        }
        if self.h == 0.0 || self.h.signum() != r.signum() {
            // A new span in the other direction: restart the step size.
            self.h = r.signum() * self.initial_step(sys, t, y, t_end)?;
        }
        let mut non_finite = 0;
        // The last rejection's non-finite stage, if that was the reason.
        let mut last_bad = None;
        loop {
            let floor = self.h_min.max(10.0 * f64::EPSILON * t.abs());
            if self.h.is_nan() || self.h.abs() < floor || self.h.abs() < f64::MIN_POSITIVE {
                // Shrunk because f is not finite: that is the real cause.
                if let Some((t, index, value)) = last_bad {
                    return Err(OdeError::NonFiniteDerivative { t, index, value });
                }
                return Err(OdeError::StepSizeTooSmall {
                    t,
                    h: self.h,
                    h_min: floor,
                });
            }
            let (h, t_new) = self.landing.apply(t, t_end, r, self.h);
            let bad = match self.trial::<M>(sys, t, y, h, t_new)? {
                Some(bad) => Some(bad),
                None => {
                    let err = error_norm(self, y, h);
                    if err.is_finite() {
                        if err <= 1.0 {
                            self.h = self.ctrl.accept(h, err, self.h_max);
                            accepted(sys, self, t, y, h)?;
                            if S > 1 && M::TABLEAU.fsal {
                                // FSAL: f(t_new, y_new) is the next step's k_1.
                                let n = self.dim;
                                self.k.copy_within((S - 1) * n..S * n, 0);
                            } else {
                                self.f_valid = false;
                            }
                            y.copy_from_slice(&self.y_new);
                            return Ok(t_new);
                        }
                        stats.rejected_steps += 1;
                        self.h = self.ctrl.reject(h, err);
                        last_bad = None;
                        None
                    } else {
                        Some((t_new, 0, err))
                    }
                }
            };
            if let Some((ts, index, value)) = bad {
                stats.rejected_steps += 1;
                non_finite += 1;
                if non_finite >= MAX_NON_FINITE_RETRIES {
                    return Err(OdeError::NonFiniteDerivative {
                        t: ts,
                        index,
                        value,
                    });
                }
                self.h = self.ctrl.reject_non_finite(h);
                last_bad = Some((ts, index, value));
            }
        }
    }
}
