//! Dormand–Prince 5(4) (DOPRI5) with FSAL, PI step-size control and its
//! continuous extension: the options and the dense output; the adaptive
//! loop is shared with the other embedded pairs (`erk.rs`), the
//! coefficients are in [`tableaux::dopri5`](crate::tableaux::dopri5).

// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::erk::{ErkCore, ErkMethod};
use crate::interpolant::{Interpolant, InterpolantKind, eval_into};
use crate::stepper::stepper_accessors;
use crate::stepsize::{Landing, PiController, StepOptions, Tolerances};
use crate::tableau::Tableau;
use crate::tableaux::dopri5::{D, TABLEAU};
use crate::{OdeError, OdeSystem, Stats, Stepper, buffer::zeros};

/// Step-size exponent 1/(q+1) of the fourth-order error estimate.
const ERROR_EXPONENT: f64 = 0.2;

/// Weight of β in the controller's α = 1/5 − 0.75 β (Hairer's DOPRI5).
const BETA_WEIGHT: f64 = 0.75;

/// Options of [`Dopri5`] (alias [`Rk45Options`]): the tolerances and step
/// bounds every adaptive stepper shares, the step-size controller, and the
/// landing on `t_end`.
///
/// Defaults: those of [`StepOptions`] (rtol 1e-3, atol 1e-6, automatic
/// initial step, `h_min = 0`, `h_max = ∞`), the DOPRI5 controller of
/// [`PiController::default`], [`Landing::StretchOrSplit`]. The maximum
/// number of steps is a setting of the driver,
/// [`Integrator::max_steps`](crate::Integrator::max_steps).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dopri5Options {
    /// Tolerances and step-size bounds.
    pub step: StepOptions,
    /// Step-size controller.
    pub controller: PiController,
    /// How the last step lands on `t_end` (default
    /// [`Landing::StretchOrSplit`]).
    pub landing: Landing,
}

/// The options' historical name, kept for existing code and the seed's users.
pub type Rk45Options = Dopri5Options;

impl Dopri5Options {
    /// The defaults with the tolerances `tol`.
    pub fn with_tol(tol: Tolerances) -> Self {
        Self {
            step: StepOptions::with_tol(tol),
            ..Self::default()
        }
    }
}

/// Dormand–Prince 5(4) adaptive stepper (the method of MATLAB's `ode45`,
/// SciPy's `RK45` and Hairer's DOPRI5); also known by its historical name
/// [`Rk45`].
///
/// Each step evaluates f six times (the seventh stage is the first stage of
/// the next step: FSAL). The fifth-order solution is propagated; the
/// difference to the embedded fourth-order one estimates the local error,
/// measured in the norm of [`Tolerances`]. Step sizes follow the
/// [`PiController`]. A stage that is NaN or infinite rejects the trial step
/// and shrinks h by 4 (after 12 such retries in a row, or when h would fall
/// below the minimum because of them, the integration fails with
/// [`OdeError::NonFiniteDerivative`] at the time of the bad stage), so a bad
/// trial never reaches the solution.
///
/// The initial step, unless given, is Hairer's heuristic (*Solving ODEs I*,
/// §II.4): h₀ = 0.01 ‖y₀‖/‖f₀‖, one explicit Euler probe to estimate the
/// second derivative, h = min(100 h₀, (0.01/max(‖f₀‖, ‖f'‖))^{1/5}), where the
/// probe and the result are kept inside the span and under `h_max`.
///
/// The last step lands exactly on `t_end`: if the remaining span is at most
/// 1.1 h the step is stretched to it, if it is under 2 h it is split in two
/// halves, so no sliver step is taken.
///
/// Buffers (7 stages, the trial state, 5 dense-output coefficient vectors) are
/// allocated once in [`Dopri5::new`]; steps do not allocate.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    core: ErkCore<7>,
    /// Dense-output coefficient vectors r_1..r_5, contiguous.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
}

/// The historical name of [`Dopri5`], kept for existing code, the README and
/// the seed's users (MATLAB's `ode45`, SciPy's `RK45`).
pub type Rk45 = Dopri5;

impl ErkMethod<7> for Dopri5 {
    type Dense = [f64; 7];
    const TABLEAU: Tableau<7, [f64; 7]> = TABLEAU;
}

impl Dopri5 {
    /// Creates a stepper for states of `dim` components, validating the
    /// options.
    ///
    /// # Errors
    /// [`OdeError::InvalidTolerance`] for an `rtol` that is not finite, not
    /// positive or not below 1, or an `atol` entry that is not finite and
    /// positive (an `rtol` below 100·eps is raised to 100·eps, see
    /// [`Tolerances`]), [`OdeError::StateLength`] for a per-component `atol`
    /// of the wrong length, [`OdeError::InvalidStepSize`] for a bad `h_init`,
    /// `h_min` or `h_max`, [`OdeError::StepBounds`] if `h_min > h_max`,
    /// [`OdeError::InvalidController`] for controller parameters out of
    /// range, and [`OdeError::DimensionTooLarge`] if the buffers for `dim`
    /// components cannot be allocated.
    pub fn new(dim: usize, options: Dopri5Options) -> Result<Self, OdeError> {
        let Dopri5Options {
            step,
            controller,
            landing,
        } = options;
        let core = ErkCore::new(
            "Rk45",
            dim,
            step,
            controller,
            landing,
            ERROR_EXPONENT,
            BETA_WEIGHT,
        )?;
        Ok(Self {
            core,
            cont: zeros("Rk45", dim, 5)?,
            t_old: 0.0,
            h_last: 0.0,
        })
    }
}

stepper_accessors!(Dopri5 {
    dim => core.dim,
    rtol => core.weights.rtol,
    next_step_size(signed) => core.h,
    last_step,
});

/// Forms the dense-output coefficients of the accepted step from (t, y)
/// with size h into `cont`. Must run before the FSAL shift, which
/// overwrites k_1.
#[inline(always)]
fn form_dense(cont: &mut [f64], core: &ErkCore<7>, y: &[f64], h: f64) {
    let n = core.dim;
    let (c0, rest) = cont.split_at_mut(n);
    let (c1, rest) = rest.split_at_mut(n);
    let (c2, rest) = rest.split_at_mut(n);
    let (c3, c4) = rest.split_at_mut(n);
    let k = &core.k;
    let y_new = &core.y_new;
    for i in 0..n {
        let ydiff = y_new[i] - y[i];
        let bspl = h * k[i] - ydiff;
        c0[i] = y[i];
        c1[i] = ydiff;
        c2[i] = bspl;
        c3[i] = ydiff - h * k[6 * n + i] - bspl;
        let mut acc = 0.0;
        for (j, d) in D.iter().enumerate() {
            acc += d * k[j * n + i];
        }
        c4[i] = h * acc;
    }
}

impl Stepper for Dopri5 {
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
        let (cont, t_old, h_last) = (&mut self.cont, &mut self.t_old, &mut self.h_last);
        self.core.step::<Self>(
            sys,
            t,
            y,
            t_end,
            stats,
            |core, y, h| core.standard_error::<Self>(y, h),
            |_sys, core, t, y, h| {
                form_dense(cont, core, y, h);
                *t_old = t;
                *h_last = h;
                Ok(())
            },
        )
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.core.check_len("dense output", out.len())?;
        let n = self.core.dim;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..n]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Dopri5,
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
            kind: InterpolantKind::Dopri5,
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
