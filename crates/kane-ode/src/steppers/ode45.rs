//! MATLAB's `ode45` step control on the Dormand–Prince 5(4) tableau: the
//! profile that takes MATLAB's steps (`/shared/ODE45.md` lists the rules).

// The stage loops index several buffers with one component index.
#![allow(clippy::needless_range_loop)]

use super::dopri5::Dopri5;
use super::erk::ErkCore;
use crate::buffer::zeros;
use crate::interpolant::{Interpolant, InterpolantKind, eval_into};
use crate::stepper::stepper_accessors;
use crate::stepsize::{Landing, PiController, StepOptions, Tolerances};
use crate::tableaux::dopri5::E;
use crate::tableaux::ntrp45::BI;
use crate::{OdeError, OdeSystem, Stats, Stepper};

/// MATLAB's error exponent 1/5.
const PW: f64 = 0.2;

/// Options of [`Ode45`], named as MATLAB's `odeset` names them.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Ode45Options {
    /// `RelTol` and `AbsTol` (MATLAB's defaults are those of
    /// [`Tolerances::default`]: 1e-3 and 1e-6). The same rules as for
    /// [`Dopri5`] (rtol in (0, 1), raised to 100·eps; atol finite and
    /// positive, scalar or per component).
    pub tol: Tolerances,
    /// `MaxStep`: `None` (the default) is MATLAB's a tenth of the span,
    /// |t_end − t0|/10.
    pub max_step: Option<f64>,
    /// `InitialStep`: `None` (the default) is MATLAB's heuristic.
    pub initial_step: Option<f64>,
}

/// The spacing of doubles at `t` (MATLAB's `eps(t)`).
fn spacing(t: f64) -> f64 {
    let a = t.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// MATLAB's `ode45`: the Dormand–Prince 5(4) pair of [`Dopri5`] (alias
/// `Rk45`) with MATLAB's step control instead of Hairer's, so that a port of
/// MATLAB code takes MATLAB's steps (with scalar or vector `AbsTol`, no
/// events of MATLAB's own, no `NonNegative`).
///
/// With `threshold_i = atol_i/rtol`, `hmin = 16·eps(t)`, `hmax = MaxStep`
/// (default a tenth of the span):
/// * initial step: `absh = min(hmax, span)`; `rh = max_i |f0_i| /
///   max(|y0_i|, threshold_i) / (0.8 rtol^{1/5})`; `absh = 1/rh` if
///   `absh·rh > 1`; then `absh = max(absh, hmin)`;
/// * each step starts from `absh = min(hmax, max(hmin, absh))` and goes to
///   `t_end` exactly if `1.1·absh ≥ |t_end − t|`; the step is
///   `h = t_new − t` ("purified");
/// * error (max norm): `err = absh · max_i |(K·E)_i| / max(|y_i|, |ynew_i|,
///   threshold_i)`, accepted when `err ≤ rtol`;
/// * rejection: fails with [`OdeError::StepSizeTooSmall`] if `absh ≤ hmin`;
///   the first rejection of a step sets `absh = max(hmin, absh·max(0.1,
///   0.8 (rtol/err)^{1/5}))`, later ones halve it;
/// * after a step accepted at the first attempt: `temp = 1.25
///   (err/rtol)^{1/5}`, `absh = absh/temp` if `temp > 0.2`, else
///   `5·absh`; after a step with a rejection `absh` is kept.
///
/// Dense output is MATLAB's `ntrp45` ([`BI`]); [`Output::Refine`](crate::Output::Refine)
/// gives MATLAB's default output of `Refine = 4` points per step. MATLAB
/// integrates through a NaN; here a non-finite stage is an
/// [`OdeError::NonFiniteDerivative`] at once. Buffers are allocated once in
/// [`Ode45::new`]; steps do not allocate.
#[derive(Debug, Clone)]
pub struct Ode45 {
    core: ErkCore<7>,
    max_step: Option<f64>,
    initial_step: Option<f64>,
    /// MaxStep in force for the current span.
    h_max: f64,
    /// MATLAB's absh: the unsigned size of the next step attempt.
    absh: f64,
    /// ntrp45 coefficients y₀, r₁..r₄ of the last step, contiguous.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
}

stepper_accessors!(Ode45 {
    rtol => core.weights.rtol,
    /// MATLAB's `absh`.
    next_step_size(unsigned) => absh,
    last_step,
});

impl Ode45 {
    /// Creates a stepper for states of `dim` components.
    ///
    /// # Errors
    /// [`OdeError::InvalidTolerance`] and [`OdeError::StateLength`] as for
    /// [`Dopri5::new`]; [`OdeError::InvalidStepSize`] for a `max_step` or
    /// `initial_step` that is not finite and positive;
    /// [`OdeError::DimensionTooLarge`].
    pub fn new(dim: usize, options: Ode45Options) -> Result<Self, OdeError> {
        let Ode45Options {
            tol,
            max_step,
            initial_step,
        } = options;
        for (name, v) in [("h_max", max_step), ("h_init", initial_step)] {
            if let Some(h) = v
                && !(h.is_finite() && h > 0.0)
            {
                return Err(OdeError::InvalidStepSize { name, value: h });
            }
        }
        // The shared core holds the tableau's buffers and the validated
        // tolerances; its own controller settings are not used.
        let core = ErkCore::new(
            "Ode45",
            dim,
            StepOptions::with_tol(tol),
            PiController::default(),
            Landing::default(),
            PW,
            0.0,
        )?;
        Ok(Self {
            core,
            max_step,
            initial_step,
            h_max: f64::INFINITY,
            absh: 0.0,
            cont: zeros("Ode45", dim, 5)?,
            t_old: 0.0,
            h_last: 0.0,
        })
    }

    /// threshold_i = atol_i / rtol.
    #[inline]
    fn threshold(&self, i: usize) -> f64 {
        self.core.weights.atol[i] / self.core.weights.rtol
    }

    /// MATLAB's initial step, with f(t0, y0) in k_1.
    fn initial_absh(&self, t0: f64, y0: &[f64], t_end: f64) -> f64 {
        let htspan = (t_end - t0).abs();
        let hmin = 16.0 * spacing(t0);
        if let Some(h) = self.initial_step {
            return self.h_max.min(hmin.max(h));
        }
        let rtol = self.core.weights.rtol;
        let mut absh = self.h_max.min(htspan);
        let mut m = 0.0f64;
        for i in 0..self.core.dim {
            m = m.max(self.core.k[i].abs() / y0[i].abs().max(self.threshold(i)));
        }
        let rh = m / (0.8 * rtol.powf(PW));
        if absh * rh > 1.0 {
            absh = 1.0 / rh;
        }
        absh.max(hmin)
    }

    /// MATLAB's error: absh · ‖(K E) / max(|y|, |ynew|, threshold)‖_∞.
    fn error(&self, y: &[f64], absh: f64) -> f64 {
        let n = self.core.dim;
        let k = &self.core.k;
        let mut m = 0.0f64;
        for i in 0..n {
            let mut e = 0.0;
            for (j, ej) in E.iter().enumerate() {
                e += ej * k[j * n + i];
            }
            let sc = y[i]
                .abs()
                .max(self.core.y_new[i].abs())
                .max(self.threshold(i));
            m = m.max(e.abs() / sc);
        }
        absh * m
    }

    /// The ntrp45 coefficients of the accepted step from (t, y) of size h.
    fn form_dense(&mut self, t: f64, y: &[f64], h: f64) {
        let n = self.core.dim;
        let k = &self.core.k;
        let (y0, r) = self.cont.split_at_mut(n);
        y0.copy_from_slice(y);
        for m in 0..4 {
            for i in 0..n {
                let mut acc = 0.0;
                for (j, bi) in BI.iter().enumerate() {
                    acc += bi[m] * k[j * n + i];
                }
                r[m * n + i] = h * acc;
            }
        }
        self.t_old = t;
        self.h_last = h;
    }
}

impl Stepper for Ode45 {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.core.check_len("y0", y0.len())?;
        self.core.eval_k1(sys, t0, y0)?;
        let htspan = (t_end - t0).abs();
        self.h_max = htspan.min(self.max_step.unwrap_or(0.1 * htspan));
        self.absh = self.initial_absh(t0, y0, t_end);
        self.core.initialized = true;
        self.cont[..self.core.dim].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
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
        self.core.ensure_k1(sys, t, y)?;
        let r = t_end - t;
        if r == 0.0 {
            return Ok(t);
        }
        let dir = r.signum();
        let rtol = self.core.weights.rtol;
        let hmin = 16.0 * spacing(t);
        let mut absh = self.h_max.min(hmin.max(self.absh));
        let mut h = dir * absh;
        let mut done = false;
        if 1.1 * absh >= r.abs() {
            h = r;
            absh = h.abs();
            done = true;
        }
        let mut nofailed = true;
        loop {
            let t_new = if done { t_end } else { t + h };
            // MATLAB "purifies" h.
            let h_step = t_new - t;
            if let Some((ts, index, value)) = self.core.trial::<Dopri5>(sys, t, y, h_step, t_new)? {
                return Err(OdeError::NonFiniteDerivative {
                    t: ts,
                    index,
                    value,
                });
            }
            let err = self.error(y, absh);
            if err > rtol {
                stats.rejected_steps += 1;
                if absh <= hmin {
                    return Err(OdeError::StepSizeTooSmall {
                        t,
                        h: dir * absh,
                        h_min: hmin,
                    });
                }
                absh = if nofailed {
                    nofailed = false;
                    hmin.max(absh * 0.1f64.max(0.8 * (rtol / err).powf(PW)))
                } else {
                    hmin.max(0.5 * absh)
                };
                h = dir * absh;
                done = false;
                continue;
            }
            self.form_dense(t, y, h_step);
            if nofailed {
                let temp = 1.25 * (err / rtol).powf(PW);
                absh = if temp > 0.2 { absh / temp } else { 5.0 * absh };
            }
            self.absh = absh;
            // FSAL: f(t_new, y_new) is the next step's k_1.
            let n = self.core.dim;
            self.core.k.copy_within(6 * n..7 * n, 0);
            y.copy_from_slice(&self.core.y_new);
            return Ok(t_new);
        }
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.core.check_len("dense output", out.len())?;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..self.core.dim]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Ntrp45,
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
            kind: InterpolantKind::Ntrp45,
            coefficients: &self.cont,
        })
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
