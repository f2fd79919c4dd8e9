//! Dormand–Prince 8(5,3) (Hairer's DOP853) with FSAL, PI step-size control
//! and its seventh-order continuous extension: the options, the combined
//! fifth/third-order error estimate and the dense output; the adaptive loop
//! is shared with the other embedded pairs (`erk.rs`), the coefficients are
//! in [`tableaux::dop853`](crate::tableaux::dop853).
// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::erk::{ErkCore, ErkMethod};
use crate::buffer::{eval_checked, zeros};
use crate::interpolant::{Interpolant, InterpolantKind, eval_into};
use crate::stepper::stepper_accessors;
use crate::stepsize::{Landing, PiController, StepOptions, Tolerances};
use crate::tableau::Tableau;
use crate::tableaux::dop853::{A_EXTRA, C_EXTRA, D_DENSE, Dop853Dense, E3, E5, TABLEAU};
use crate::{OdeError, OdeSystem, Stats, Stepper};

/// Step-size exponent 1/8 of the seventh-order error estimate (Hairer's
/// `expo1` with β = 0; SciPy's `error_estimator_order = 7`).
const ERROR_EXPONENT: f64 = 1.0 / 8.0;

/// Weight of β in the controller's α = 1/8 − 0.2 β (Hairer's DOP853).
const BETA_WEIGHT: f64 = 0.2;

/// Options of [`Dop853`]: the fields of [`Dopri5Options`](crate::Dopri5Options),
/// with the controller of Hairer's code as default.
///
/// Defaults: those of [`StepOptions`] (rtol 1e-3, atol 1e-6, Hairer's
/// initial step, here with exponent 1/8, `h_min = 0`, `h_max = ∞`), the
/// controller of Hairer's `dop853.f`: safety 0.9, fac_min 1/3, fac_max 6,
/// β = 0, and [`Landing::StretchOrSplit`]. SciPy's `DOP853` uses fac_min
/// 0.2 and fac_max 10 with β = 0 ([`Dop853Options::scipy`]); with those its
/// steps are SciPy's.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dop853Options {
    /// Tolerances and step-size bounds.
    pub step: StepOptions,
    /// Step-size controller.
    pub controller: PiController,
    /// How the last step lands on `t_end` (default
    /// [`Landing::StretchOrSplit`]).
    pub landing: Landing,
}

impl Default for Dop853Options {
    fn default() -> Self {
        Self {
            step: StepOptions::default(),
            controller: PiController {
                safety: 0.9,
                fac_min: 1.0 / 3.0,
                fac_max: 6.0,
                beta: 0.0,
            },
            landing: Landing::StretchOrSplit,
        }
    }
}

impl Dop853Options {
    /// The defaults (Hairer's controller) with the tolerances `tol`.
    pub fn with_tol(tol: Tolerances) -> Self {
        Self {
            step: StepOptions::with_tol(tol),
            ..Self::default()
        }
    }

    /// SciPy's `DOP853` settings (safety 0.9, fac_min 0.2, fac_max 10, β = 0,
    /// the last step clipped at `t_end`: [`Landing::Clip`]) with the
    /// tolerances `tol`.
    pub fn scipy(tol: Tolerances) -> Self {
        Self {
            step: StepOptions::with_tol(tol),
            controller: PiController {
                safety: 0.9,
                fac_min: 0.2,
                fac_max: 10.0,
                beta: 0.0,
            },
            landing: Landing::Clip,
        }
    }
}

/// Dormand–Prince 8(5,3): Hairer's DOP853, also SciPy's `DOP853`.
///
/// Each step evaluates f 12 times (the 13th stage is the next step's first:
/// FSAL). The eighth-order solution is propagated. The error estimate
/// combines the fifth-order (e5) and third-order (e3) embedded differences,
/// as Hairer's code does:
///
/// ‖err‖ = |h| · ‖e5‖² / sqrt( n (‖e5‖² + 0.01 ‖e3‖²) ),
///
/// with the sums scaled component by component by atol_i + rtol·max(|y_i|,
/// |y_new,i|) ([`Tolerances`]); it behaves like an estimate of order 7,
/// hence the controller exponent 1/8. Step sizes follow the
/// [`PiController`]; non-finite stages, the initial step and the landing on
/// `t_end` are handled as in [`Dopri5`](crate::Dopri5).
///
/// Dense output is the seventh-order continuous extension, which costs three
/// more evaluations per step it is formed for. A stepper used directly forms
/// it on every accepted step ([`Stepper::set_dense_output`] switches that
/// off). The [`Integrator`](crate::Integrator) defers it
/// ([`Stepper::defer_dense_output`]) and forms it only on the steps whose
/// dense output it uses (those containing an output time, every step with
/// events, refined output or a kept dense output), as SciPy's `solve_ivp`
/// does. Buffers (16 stages, 8 interpolant vectors, 5 states) are
/// allocated once in [`Dop853::new`]; steps do not allocate.
#[derive(Debug, Clone)]
pub struct Dop853 {
    core: ErkCore<13>,
    /// Stages 14–16 of the dense output.
    k_extra: Vec<f64>,
    y_extra: Vec<f64>,
    /// Interpolant vectors r_0..r_7, contiguous.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
    dense: bool,
    /// Dense output formed on request only ([`Stepper::prepare_dense_output`]).
    deferred: bool,
    /// The last accepted step's dense output is not formed yet (deferred).
    pending: bool,
    /// The last accepted step's dense output can no longer be formed: it was
    /// pending when a later attempt overwrote its stages and then failed,
    /// so `cont` still holds an older step's polynomial.
    lost: bool,
    /// Start state and first stage of the last accepted step, kept for a
    /// deferred dense output (the FSAL shift overwrites the first stage).
    y_prev: Vec<f64>,
    k0_prev: Vec<f64>,
}

impl ErkMethod<13> for Dop853 {
    type Dense = Dop853Dense;
    const TABLEAU: Tableau<13, Dop853Dense> = TABLEAU;
}

impl Dop853 {
    /// Creates a stepper for states of `dim` components, validating the
    /// options.
    ///
    /// # Errors
    /// As [`Dopri5::new`](crate::Dopri5::new).
    pub fn new(dim: usize, options: Dop853Options) -> Result<Self, OdeError> {
        let Dop853Options {
            step,
            controller,
            landing,
        } = options;
        let core = ErkCore::new(
            "Dop853",
            dim,
            step,
            controller,
            landing,
            ERROR_EXPONENT,
            BETA_WEIGHT,
        )?;
        Ok(Self {
            core,
            k_extra: zeros("Dop853", dim, 3)?,
            y_extra: zeros("Dop853", dim, 1)?,
            cont: zeros("Dop853", dim, 8)?,
            t_old: 0.0,
            h_last: 0.0,
            dense: true,
            deferred: false,
            lost: false,
            pending: false,
            y_prev: zeros("Dop853", dim, 1)?,
            k0_prev: zeros("Dop853", dim, 1)?,
        })
    }
}

stepper_accessors!(Dop853 {
    dim => core.dim,
    rtol => core.weights.rtol,
    next_step_size(signed) => core.h,
    last_step,
});

/// Hairer's combined error norm of the trial in `core`.
#[inline(always)]
fn error_norm(core: &ErkCore<13>, y: &[f64], h: f64) -> f64 {
    let n = core.dim;
    if n == 0 {
        return 0.0;
    }
    let k = &core.k;
    let (mut n5, mut n3) = (0.0, 0.0);
    for i in 0..n {
        let (mut e5, mut e3) = (0.0, 0.0);
        for j in 0..13 {
            e5 += E5[j] * k[j * n + i];
            e3 += E3[j] * k[j * n + i];
        }
        let sc = core.weights.scale(i, y[i], core.y_new[i]);
        let (r5, r3) = (e5 / sc, e3 / sc);
        n5 += r5 * r5;
        n3 += r3 * r3;
    }
    if n5 == 0.0 && n3 == 0.0 {
        return 0.0;
    }
    h.abs() * n5 / ((n5 + 0.01 * n3) * n as f64).sqrt()
}

/// The three extra stages and the interpolant of the accepted step from
/// (t, y) with size h and first stage `k0`; stages 2–13 are those in `core`
/// (its first stage may already be the next step's, after the FSAL shift)
/// and `core.y_new` is the step's end state.
#[allow(clippy::too_many_arguments)]
fn form_dense(
    sys: &mut dyn OdeSystem,
    core: &ErkCore<13>,
    k0: &[f64],
    k_extra: &mut [f64],
    y_extra: &mut [f64],
    cont: &mut [f64],
    t: f64,
    y: &[f64],
    h: f64,
) -> Result<(), OdeError> {
    let n = core.dim;
    let k = &core.k;
    // Stage s (13, 14, 15 zero-based) uses stages 0..s: the 13 of the step,
    // then the extra ones already computed.
    for e in 0..3 {
        let a = &A_EXTRA[e];
        for i in 0..n {
            let mut acc = a[0] * k0[i];
            for j in 1..13 {
                acc += a[j] * k[j * n + i];
            }
            for j in 0..e {
                acc += a[13 + j] * k_extra[j * n + i];
            }
            y_extra[i] = y[i] + h * acc;
        }
        let ts = t + C_EXTRA[e] * h;
        let (_, out) = k_extra.split_at_mut(e * n);
        if let Some((index, value)) = eval_checked(sys, ts, y_extra, &mut out[..n])? {
            return Err(OdeError::NonFiniteDerivative {
                t: ts,
                index,
                value,
            });
        }
    }
    let (r0, rest) = cont.split_at_mut(n);
    let (r1, rest) = rest.split_at_mut(n);
    let (r2, rest) = rest.split_at_mut(n);
    let (r3, r47) = rest.split_at_mut(n);
    let y_new = &core.y_new;
    for i in 0..n {
        let dy = y_new[i] - y[i];
        let hf0 = h * k0[i];
        r0[i] = y[i];
        r1[i] = dy;
        r2[i] = hf0 - dy;
        r3[i] = 2.0 * dy - (h * k[12 * n + i] + hf0);
        for (m, d) in D_DENSE.iter().enumerate() {
            let mut acc = d[0] * k0[i];
            for j in 1..13 {
                acc += d[j] * k[j * n + i];
            }
            for j in 0..3 {
                acc += d[13 + j] * k_extra[j * n + i];
            }
            r47[m * n + i] = h * acc;
        }
    }
    Ok(())
}

impl Stepper for Dop853 {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.core.init(sys, t0, y0, t_end)?;
        // Before the first step, dense output returns y0.
        self.cont[..self.core.dim].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
        // Nothing of an earlier run stays pending or lost.
        self.pending = false;
        self.lost = false;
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
        self.core.check_len("y", y.len())?;
        if !self.core.initialized {
            self.init(sys, t, y, t_end)?;
        }
        let (dense, deferred) = (self.dense, self.deferred);
        let (k_extra, y_extra, cont) = (&mut self.k_extra, &mut self.y_extra, &mut self.cont);
        let (y_prev, k0_prev) = (&mut self.y_prev, &mut self.k0_prev);
        let (t_old, h_last, pending) = (&mut self.t_old, &mut self.h_last, &mut self.pending);
        // A pending dense output cannot be formed once this attempt has
        // overwritten the stages; if the attempt fails, `t_old` and `h_last`
        // still name that step while `cont` is an older one's: lost.
        if *pending {
            self.lost = true;
        }
        *pending = false;
        let lost = &mut self.lost;
        self.core.step::<Self>(
            sys,
            t,
            y,
            t_end,
            stats,
            |core, y, h| error_norm(core, y, h),
            |sys, core, t, y, h| {
                *t_old = t;
                *h_last = h;
                *lost = false;
                if dense && deferred {
                    // Two copies instead of three evaluations: the stages
                    // are formed only if asked for (prepare_dense_output).
                    y_prev.copy_from_slice(y);
                    k0_prev.copy_from_slice(&core.k[..core.dim]);
                    *pending = true;
                } else if dense {
                    let k0 = &core.k[..core.dim];
                    form_dense(sys, core, k0, k_extra, y_extra, cont, t, y, h)?;
                }
                Ok(())
            },
        )
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.core.check_len("dense output", out.len())?;
        if !self.dense {
            return Err(OdeError::DenseOutputUnavailable);
        }
        if self.pending || self.lost {
            // Deferred and not prepared (or no longer preparable): refuse
            // rather than give an older step's polynomial.
            return Err(OdeError::DenseOutputUnavailable);
        }
        let n = self.core.dim;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..n]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Dop853,
            self.t_old,
            self.h_last,
            &self.cont,
            t,
            out,
        );
        Ok(())
    }

    fn interpolant(&self) -> Option<Interpolant<'_>> {
        (self.dense && !self.pending && !self.lost && self.h_last != 0.0).then_some(Interpolant {
            t_start: self.t_old,
            h: self.h_last,
            kind: InterpolantKind::Dop853,
            coefficients: &self.cont,
        })
    }

    fn set_dense_output(&mut self, needed: bool) {
        self.dense = needed;
    }

    fn defer_dense_output(&mut self) -> bool {
        self.deferred = true;
        true
    }

    fn prepare_dense_output(&mut self, sys: &mut dyn OdeSystem) -> Result<(), OdeError> {
        if !self.pending {
            return Ok(());
        }
        form_dense(
            sys,
            &self.core,
            &self.k0_prev,
            &mut self.k_extra,
            &mut self.y_extra,
            &mut self.cont,
            self.t_old,
            &self.y_prev,
            self.h_last,
        )?;
        self.pending = false;
        Ok(())
    }

    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        self.core.state_modified(sys, t, y)
    }
}
