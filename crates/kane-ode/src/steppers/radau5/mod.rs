//! Radau IIA of order 5 (three stages), the implicit method of Hairer &
//! Wanner's RADAU5 and SciPy's `Radau`, for stiff systems.
//!
//! Facts used (Hairer & Wanner, *Solving ODEs II*, §IV.8; the constants and
//! the rules below as in SciPy's `scipy/integrate/_ivp/radau.py`):
//!
//! **Stages.** The stage increments Z = (z₁, z₂, z₃), z_i = Y_i − y, solve
//! Z = h (A ⊗ I) F(Z). With A⁻¹ = T Λ T⁻¹ (one real eigenvalue μ_real and a
//! complex pair μ_complex = α ± iβ), the simplified Newton iteration on
//! W = (T⁻¹ ⊗ I) Z splits into one real n×n system with matrix
//! μ_real/h·I − J and one complex n×n system with matrix
//! μ_complex/h·I − J, J ≈ ∂f/∂y at the step's start. h is the step as
//! represented, t_new − t (SciPy's): the stages and y_new = y + z₃ belong to
//! the time the stepper reports, so rounding t + h does not drift the time
//! against the state (over 10⁴ steps that drift reaches 10⁻¹² relative,
//! the whole error at rtol 1e-10 on the Oregonator).
//!
//! **Newton stopping rule.** With ‖·‖ the RMS norm over the 3n components
//! of ΔW_k scaled by atol_i + rtol |y_i|, the rate
//! θ_k = ‖ΔW_k‖ / ‖ΔW_{k−1}‖ (from the second iteration on) and
//!
//! η = max(10 eps / rtol, min(0.03, √rtol)),
//!
//! the iteration has converged when ‖ΔW_k‖ = 0 or
//! θ_k / (1 − θ_k) · ‖ΔW_k‖ < η (the error left after a contraction
//! θ_k, below η), and it is given up when θ_k ≥ 1 or
//! θ_k^(k_max − k) / (1 − θ_k) · ‖ΔW_k‖ > η (η is out of reach in the
//! k_max = 6 iterations allowed; k counted from 0). Given up with a
//! Jacobian of an earlier step, J is evaluated afresh and the attempt
//! repeated; given up with a fresh J, h is halved. The first iteration,
//! which has no rate, ends the iteration only if ‖ΔW₀‖ = 0, unless
//! [`NewtonConvergence::HairerWanner`] is chosen (Hairer and Wanner's
//! test with the factor carried from the last measured rate).
//!
//! **Error estimate.** With γ₀ = μ_real and e the embedded formula's
//! weights (E in [`tableaux::radau5`](crate::tableaux::radau5)),
//!
//! err = (γ₀/h · I − J)⁻¹ (f(t, y) + (e · Z)/h),
//!
//! one solve with the real LU factors already formed (the factor (γ₀/h)⁻¹
//! of Hairer's E = (γ₀ h)⁻¹ ... is in the solve: it damps the stiff
//! components, so the estimate stays bounded as h|λ| grows). After a
//! rejection of the same step, an estimate whose norm is above 1 is
//! refined once by one more evaluation: err ← (γ₀/h · I − J)⁻¹
//! (f(t, y + err) + (e · Z)/h) (SciPy's; Hairer's RADAU5 refines at the
//! first step too). Its norm is the RMS of err_i / (atol_i + rtol ·
//! max(|y_i|, |y_new,i|)); the step is accepted when it is at most 1.
//!
//! **Step size.** Gustafsson's predictive controller, as SciPy:
//! h_new = h · min(10, s · min(1, (h/h_old) (err_old/err)^(1/4)) · err^(−1/4)),
//! with s = 0.9 (2 k_max + 1)/(2 k_max + k) for k Newton iterations, and
//! h_old, err_old the size first tried at the previous step (a rejection
//! there makes the next step more cautious) and that step's error; without
//! them (the first step, or a step a bound moved) the bracket is 1. A
//! rejection shrinks h by at least the factor 0.2. After an accepted step a
//! factor below 1.2 (a decrease too) is not applied, to keep the LU
//! factors, unless J is re-evaluated. The initial
//! step is Hairer's with the estimate's order 3 (SciPy's
//! `select_initial_step`). The dense output is the collocation polynomial.

// The stage loops index several buffers with one component index.
#![allow(clippy::needless_range_loop)]

mod error_estimate;
mod newton;
mod options;

pub use options::{JacobianRefresh, NewtonConvergence, Radau5Options};

use nalgebra::Complex;

use error_estimate::predict_factor;
use newton::Stages;

use crate::buffer::{check_len, first_non_finite, zeros};
use crate::dense_lu::DenseLu;
use crate::interpolant::{Interpolant, InterpolantKind, eval_into};
use crate::stepper::stepper_accessors;
use crate::stepsize::{StepBounds, Weights, hairer_initial_step};
use crate::tableaux::radau5::P;
use crate::{OdeError, OdeSystem, Stats, Stepper};

/// Newton iterations per attempt (RADAU5's and SciPy's default).
const NEWTON_MAXITER: usize = 6;
/// Bounds of the step-size factor.
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// Consecutive singular iteration matrices (each halving h) tolerated.
const MAX_SINGULAR: usize = 5;

/// Radau IIA order-5 implicit stepper for stiff systems (Hairer & Wanner's
/// RADAU5, SciPy's `Radau`).
///
/// Each attempt solves the three-stage collocation system by a simplified
/// Newton iteration (at most 6 iterations) with the Jacobian J of
/// [`OdeSystem::jacobian`] (analytic if the system provides it, otherwise
/// the adaptive forward differences of
/// [`finite_difference_jacobian`](crate::finite_difference_jacobian), whose
/// per-column increments the stepper keeps for the whole integration, with
/// its atol as threshold) and two LU decompositions, of the real
/// (μ_real/h·I − J) and of the complex (μ_complex/h·I − J) iteration
/// matrix. J is kept across steps while the iteration converges fast (by
/// default it is re-evaluated after a step that needed more than 2
/// iterations at a contraction rate above 10⁻³, or when an iteration
/// fails; [`JacobianRefresh`] sets the rule: renew a cheap analytic J
/// more often; [`NewtonConvergence`] when the iteration stops: SciPy's
/// test, at least two iterations, or Hairer and Wanner's); the LU factors
/// are kept while the step size is unchanged
/// (a proposed change below 20 % is not made, to keep them; on the cut
/// last step, see below).
///
/// Failures: an iteration that does not converge with a fresh Jacobian
/// halves h; when h falls below the minimum that way the integration ends
/// with [`OdeError::NewtonFailure`]. A singular iteration matrix halves h,
/// at most 5 times in a row, then [`OdeError::SingularIterationMatrix`].
/// An error estimate above 1 rejects the step ([`Stats::rejected_steps`])
/// and shrinks h by Gustafsson's predictive controller.
///
/// The last step is cut to land on `t_end`. Under SciPy's Newton test its
/// iteration uses the LU factors of the longer step, as SciPy's does (if
/// they do not contract, the iteration takes a fresh Jacobian and
/// factors, or, with a fresh Jacobian already, halves h), and drops them
/// after the step; under Hairer and Wanner's it factors anew, as RADAU5
/// does. Dense output is the
/// collocation polynomial of the step (order 3 uniformly, exact at the
/// step's ends). [`Stats::jacobian_evaluations`] and
/// [`Stats::lu_decompositions`] count the linear-algebra work. Buffers
/// (including two n×n matrices and the Jacobian) are allocated once in
/// [`Radau5::new`]; steps do not allocate.
///
/// ```
/// use kane_ode::{FnSystem, Integrator, Output, Radau5, Radau5Options, Tolerances};
///
/// // A stiff linear system: y' = -1000 (y - cos t), smooth solution ≈ cos t.
/// let mut sys = FnSystem::new(1, |t: f64, y: &[f64], d: &mut [f64]| {
///     d[0] = -1000.0 * (y[0] - t.cos());
/// });
/// let opts = Radau5Options::with_tol(Tolerances { rtol: 1e-6, atol: 1e-9.into() });
/// let mut stepper = Radau5::new(1, opts)?;
/// let sol = Integrator::new()
///     .output(Output::Final)
///     .run(&mut sys, &mut stepper, 0.0, &[1.0], 10.0)?;
/// // Exact: y = (1e6 cos t + 1e3 sin t)/(1e6 + 1) + e^{-1000 t}/(1e6 + 1).
/// let exact = (1e6 * 10f64.cos() + 1e3 * 10f64.sin()) / (1e6 + 1.0);
/// assert!((sol.y_final[0] - exact).abs() < 1e-6);
/// // Stiffness does not dictate the step: far fewer than the ~4000 steps
/// // an explicit method needs for stability alone.
/// assert!(sol.stats.accepted_steps < 200);
/// # Ok::<(), kane_ode::OdeError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Radau5 {
    dim: usize,
    weights: Weights,
    h_init: Option<f64>,
    h_min: f64,
    h_max: f64,
    newton_tol: f64,
    jacobian_refresh: JacobianRefresh,
    newton_convergence: NewtonConvergence,
    /// θ/(1 − θ) of the last Newton iteration that measured a rate θ (the
    /// first iteration's test under [`NewtonConvergence::HairerWanner`]).
    contraction: f64,
    /// Unsigned size of the next attempt.
    h_abs: f64,
    /// Accepted step size and error norm of the previous step (predictive
    /// controller); 0 before the first one.
    h_abs_old: f64,
    err_old: f64,
    /// f at the current (t, y).
    f: Vec<f64>,
    f_new: Vec<f64>,
    y_new: Vec<f64>,
    /// Column-major Jacobian and the work space of its default (the
    /// finite-difference increment factors, kept for the whole
    /// integration, thresholds atol, and scratch: 5n values).
    jac: Vec<f64>,
    jac_work: Vec<f64>,
    /// A Jacobian is in `jac`; it was evaluated at the current (t, y).
    jac_valid: bool,
    jac_current: bool,
    lu_real: DenseLu<f64>,
    lu_complex: DenseLu<Complex<f64>>,
    /// The LU factors belong to the current Jacobian and step size: they
    /// are formed anew only after a change of either (SciPy's rule; the
    /// step as represented, t_new − t, varies by round-off from step to
    /// step without being a change), except in a last step cut under
    /// SciPy's Newton test, which uses the longer step's and drops them.
    lu_valid: bool,
    /// Z, W (3 vectors each), a stage state and derivative, the error.
    z: Vec<f64>,
    w: Vec<f64>,
    y_stage: Vec<f64>,
    f_stage: Vec<f64>,
    err: Vec<f64>,
    scale: Vec<f64>,
    rhs_real: Vec<f64>,
    rhs_complex: Vec<Complex<f64>>,
    /// Dense output: y_n and the polynomial's three coefficient vectors.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
    /// The last step's polynomial may start the next Newton iteration (not
    /// after a state change).
    predict: bool,
    initialized: bool,
}

stepper_accessors!(Radau5 {
    dim => dim,
    next_step_size(unsigned) => h_abs,
    last_step,
});

impl Radau5 {
    /// Creates a stepper for states of `dim` components, validating the
    /// options.
    ///
    /// # Errors
    /// [`OdeError::InvalidTolerance`] and [`OdeError::StateLength`] for bad
    /// tolerances (as [`Tolerances`](crate::Tolerances)), [`OdeError::InvalidStepSize`] for a
    /// bad `h_init`, `h_min` or `h_max`, [`OdeError::StepBounds`] if
    /// `h_min > h_max`, [`OdeError::InvalidJacobianRefresh`] for a
    /// negative or non-finite refresh rate, [`OdeError::DimensionTooLarge`]
    /// if the buffers (three n×n matrices) cannot be allocated.
    pub fn new(dim: usize, options: Radau5Options) -> Result<Self, OdeError> {
        const NAME: &str = "Radau5";
        let StepBounds {
            weights,
            h_init,
            h_min,
            h_max,
        } = options.step.validate(dim, NAME)?;
        let jacobian_refresh = options.jacobian_refresh.validate()?;
        let rtol = weights.rtol;
        // SciPy's Newton tolerance: max(10 eps / rtol, min(0.03, √rtol)).
        let newton_tol = (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt()));
        let nn = dim
            .checked_mul(dim)
            .ok_or(OdeError::DimensionTooLarge { what: NAME, dim })?;
        let mut rhs_complex = Vec::new();
        rhs_complex
            .try_reserve_exact(dim)
            .map_err(|_| OdeError::DimensionTooLarge { what: NAME, dim })?;
        rhs_complex.resize(dim, Complex::new(0.0, 0.0));
        Ok(Self {
            dim,
            weights,
            h_init,
            h_min,
            h_max,
            newton_tol,
            jacobian_refresh,
            newton_convergence: options.newton_convergence,
            contraction: 1.0,
            h_abs: 0.0,
            h_abs_old: 0.0,
            err_old: 0.0,
            f: zeros(NAME, dim, 1)?,
            f_new: zeros(NAME, dim, 1)?,
            y_new: zeros(NAME, dim, 1)?,
            jac: zeros(NAME, nn, 1)?,
            jac_work: zeros(NAME, dim, 5)?,
            jac_valid: false,
            jac_current: false,
            lu_real: DenseLu::new(NAME, dim)?,
            lu_complex: DenseLu::new(NAME, dim)?,
            lu_valid: false,
            z: zeros(NAME, dim, 3)?,
            w: zeros(NAME, dim, 3)?,
            y_stage: zeros(NAME, dim, 1)?,
            f_stage: zeros(NAME, dim, 1)?,
            err: zeros(NAME, dim, 1)?,
            scale: zeros(NAME, dim, 1)?,
            rhs_real: zeros(NAME, dim, 1)?,
            rhs_complex,
            cont: zeros(NAME, dim, 4)?,
            t_old: 0.0,
            h_last: 0.0,
            predict: false,
            initialized: false,
        })
    }

    /// Completes the accepted step from (t, y) of signed size h to t_new
    /// (the new state in `y_new`): f there, the dense output (y_n and Zᵀ P),
    /// the new state in `y`, and a fresh Jacobian if `recompute_jac`.
    #[allow(clippy::too_many_arguments)]
    fn accept(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_new: f64,
        h: f64,
        recompute_jac: bool,
        stats: &mut Stats,
    ) -> Result<(), OdeError> {
        let n = self.dim;
        sys.rhs(t_new, &self.y_new, &mut self.f_new)?;
        if let Some((index, value)) = first_non_finite(&self.f_new) {
            return Err(OdeError::NonFiniteDerivative {
                t: t_new,
                index,
                value,
            });
        }
        // Dense output: y_n and Zᵀ P.
        {
            let (c0, rest) = self.cont.split_at_mut(n);
            c0.copy_from_slice(y);
            for i in 0..n {
                let (z0, z1, z2) = (self.z[i], self.z[n + i], self.z[2 * n + i]);
                for k in 0..3 {
                    rest[k * n + i] = z0 * P[0][k] + z1 * P[1][k] + z2 * P[2][k];
                }
            }
        }
        self.t_old = t;
        self.h_last = h;
        self.predict = true;
        y.copy_from_slice(&self.y_new);
        std::mem::swap(&mut self.f, &mut self.f_new);
        if recompute_jac {
            self.eval_jacobian(sys, t_new, y, stats)?;
        } else {
            self.jac_current = false;
        }
        Ok(())
    }

    /// Evaluates f(t, y) into `self.f`, refusing a non-finite one.
    fn eval_f(&mut self, sys: &mut dyn OdeSystem, t: f64, y: &[f64]) -> Result<(), OdeError> {
        sys.rhs(t, y, &mut self.f)?;
        if let Some((index, value)) = first_non_finite(&self.f) {
            return Err(OdeError::NonFiniteDerivative { t, index, value });
        }
        Ok(())
    }
}

impl Stepper for Radau5 {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        check_len("y0", self.dim, y0.len())?;
        self.eval_f(sys, t0, y0)?;
        self.h_abs = hairer_initial_step(
            sys,
            &self.weights,
            t0,
            y0,
            t_end,
            &self.f,
            &mut self.f_stage,
            &mut self.y_stage,
            self.h_init,
            self.h_max,
            0.25,
        )?;
        self.h_abs_old = 0.0;
        self.err_old = 0.0;
        self.jac_valid = false;
        self.jac_current = false;
        // A new integration: the finite-difference factors start afresh.
        crate::init_finite_difference_work(&mut self.jac_work, &self.weights.atol)?;
        self.lu_valid = false;
        self.contraction = 1.0;
        self.cont[..self.dim].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
        self.predict = false;
        self.initialized = true;
        Ok(())
    }

    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        check_len("y", self.dim, y.len())?;
        if !self.initialized {
            self.init(sys, t, y, t_end)?;
        }
        let n = self.dim;
        let dir = if t_end >= t { 1.0 } else { -1.0 };
        // Round-off floor of the step size at t (SciPy's 10·ulp).
        let ulp = (next_toward(t, dir) - t).abs();
        let min_step = (10.0 * ulp).max(self.h_min);
        let mut h_abs = self.h_abs.min(self.h_max).max(min_step);
        let (mut h_abs_old, mut err_old) = (self.h_abs_old, self.err_old);
        if h_abs != self.h_abs {
            // A bound moved the step: no predictive memory (SciPy's rule).
            // The LU factors are already invalid (a size above h_max comes
            // from a step-size change) or off by round-off (the 10 ulp floor).
            (h_abs_old, err_old) = (0.0, 0.0);
        }
        let mut rejected = false;
        let mut newton_failed = false;
        let mut singular = 0;
        // The attempt is a cut whose iteration uses the longer step's factors.
        let mut kept_for_longer;
        let (t_new, h, err_norm, safety, recompute_jac) = loop {
            let h = dir * h_abs;
            let mut t_new = t + h;
            kept_for_longer = false;
            if dir * (t_new - t_end) >= 0.0 {
                if dir * (t_new - t_end) > 0.0 {
                    // Cut to land on t_end: another step size.
                    if self.newton_convergence.refactors_cut_step() {
                        self.lu_valid = false;
                    } else {
                        kept_for_longer = self.lu_valid;
                    }
                }
                t_new = t_end;
            } else if h_abs < min_step {
                return Err(if newton_failed {
                    OdeError::NewtonFailure {
                        t,
                        h,
                        h_min: min_step,
                    }
                } else {
                    OdeError::StepSizeTooSmall {
                        t,
                        h,
                        h_min: min_step,
                    }
                });
            }
            // The step as represented (SciPy's): the stages and the new
            // state belong to t + h exactly, so rounding t + h does not
            // drift the time against the state (about 10⁻¹² relative over
            // 10⁴ steps, the whole error at rtol 1e-10).
            let h = t_new - t;
            h_abs = h.abs();
            let (iterations, rate) = match self.solve_stages(sys, t, y, h, t_new, stats)? {
                Stages::Converged { iterations, rate } => (iterations, rate),
                Stages::Singular(which) => {
                    singular += 1;
                    stats.rejected_steps += 1;
                    if singular >= MAX_SINGULAR {
                        return Err(OdeError::SingularIterationMatrix {
                            which,
                            t,
                            h,
                            attempts: singular,
                        });
                    }
                    h_abs *= 0.5;
                    continue;
                }
                Stages::NotConverged => {
                    newton_failed = true;
                    stats.rejected_steps += 1;
                    h_abs *= 0.5;
                    self.lu_valid = false;
                    continue;
                }
            };
            newton_failed = false;
            for i in 0..n {
                self.y_new[i] = y[i] + self.z[2 * n + i];
            }
            let err_norm = self.estimate_error(sys, t, y, h, rejected)?;
            let safety =
                0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iterations) as f64;
            if err_norm <= 1.0 && first_non_finite(&self.y_new).is_none() {
                let recompute = self.jacobian_refresh.renews(iterations, rate);
                break (t_new, h, err_norm, safety, recompute);
            }
            let factor = predict_factor(h_abs, h_abs_old, err_norm, err_old);
            // A NaN factor (non-finite error) takes the smallest one.
            h_abs *= (safety * factor).max(MIN_FACTOR);
            self.lu_valid = false;
            rejected = true;
            stats.rejected_steps += 1;
        };
        let mut factor = predict_factor(h_abs, h_abs_old, err_norm, err_old);
        factor = (safety * factor).min(MAX_FACTOR);
        if !recompute_jac && factor < 1.2 {
            // Keep h, and with it the LU factors.
            factor = 1.0;
        } else {
            self.lu_valid = false;
        }
        if kept_for_longer {
            // They belong to the longer step: a step on from here (past
            // the old t_end) factors anew.
            self.lu_valid = false;
        }
        self.accept(sys, t, y, t_new, h, recompute_jac, stats)?;
        // SciPy's predictive memory: the size first tried at this step
        // (not the accepted one), so a rejection here makes the next step
        // more cautious (h/h_old < 1 in the predictive factor).
        self.h_abs_old = self.h_abs;
        self.err_old = err_norm;
        self.h_abs = h_abs * factor;
        Ok(t_new)
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        check_len("dense output", self.dim, out.len())?;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..self.dim]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Radau5,
            self.t_old,
            self.h_last,
            &self.cont,
            t,
            out,
        );
        Ok(())
    }

    fn interpolant(&self) -> Option<Interpolant<'_>> {
        (self.h_last != 0.0).then_some(Interpolant {
            t_start: self.t_old,
            h: self.h_last,
            kind: InterpolantKind::Radau5,
            coefficients: &self.cont,
        })
    }

    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        check_len("y", self.dim, y.len())?;
        self.eval_f(sys, t, y)?;
        // The Jacobian and the predictor belong to the old state.
        self.jac_valid = false;
        self.jac_current = false;
        self.lu_valid = false;
        self.predict = false;
        self.contraction = 1.0;
        Ok(())
    }
}

/// The next representable number after `t` in direction `dir` (±1).
fn next_toward(t: f64, dir: f64) -> f64 {
    if t == 0.0 {
        return dir * f64::from_bits(1);
    }
    let bits = t.to_bits();
    // Away from zero increments the magnitude's bits, towards zero decrements.
    if (t > 0.0) == (dir > 0.0) {
        f64::from_bits(bits + 1)
    } else {
        f64::from_bits(bits - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_toward_steps_one_ulp() {
        assert_eq!(next_toward(1.0, 1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_toward(1.0, -1.0), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(next_toward(-1.0, -1.0), -1.0 - f64::EPSILON);
        assert!(next_toward(0.0, -1.0) < 0.0);
    }
}
