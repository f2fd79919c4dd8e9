//! Dormand–Prince 5(4) (DOPRI5) with FSAL, PI step-size control and its
//! continuous extension: the options and the dense output; the adaptive
//! loop is shared with the other embedded pairs (`erk.rs`), the
//! coefficients are in [`tableaux::dopri5`](crate::tableaux::dopri5).

use super::combine::{combine_stages, stage_slices};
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
/// Dense output is the continuous extension of order 4 (Hairer's `contd5`).
/// A stepper used directly forms it on every accepted step; the
/// [`Integrator`](crate::Integrator) defers it
/// ([`Stepper::defer_dense_output`]) and forms it only on the steps whose
/// dense output it uses (those containing an output time, every step with
/// events, refined output or a kept dense output), from the same numbers in
/// the same operations, so the values are the same either way.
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
    /// Dense output formed on request only ([`Stepper::prepare_dense_output`]).
    deferred: bool,
    /// Whether `cont` holds the last accepted step's coefficients.
    dense: DenseState,
}

/// The state of [`Dopri5`]'s dense-output coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DenseState {
    /// Formed for the step from `t_old` of size `h_last` (or, with
    /// `h_last = 0`, the initial state).
    Formed,
    /// Deferred: what is needed to form them is kept (see
    /// [`keep_for_dense`]).
    Pending,
    /// Deferred and not formed before the next step overwrote the stages:
    /// dense output is refused until a step is accepted.
    Lost,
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
            deferred: false,
            dense: DenseState::Formed,
        })
    }
}

stepper_accessors!(Dopri5 {
    dim => core.dim,
    rtol => core.weights.rtol,
    next_step_size(signed) => core.h,
    last_step,
});

/// Keeps what the dense output of the accepted step from `y` needs beyond
/// the stages that stay in `core` until the next trial: `y` itself (r_1)
/// and the first stage (in r_3's place), which the FSAL shift overwrites.
/// Must run before that shift.
#[inline(always)]
fn keep_for_dense(cont: &mut [f64], core: &ErkCore<7>, y: &[f64]) {
    let n = core.dim;
    cont[..n].copy_from_slice(&y[..n]);
    cont[2 * n..3 * n].copy_from_slice(&core.k[..n]);
}

/// Forms the dense-output coefficients of the accepted step of size `h`
/// into `cont`, from what [`keep_for_dense`] kept there and stages 2–7 and
/// the end state in `core` (after the FSAL shift too: it only overwrites
/// the first stage).
///
/// With ydiff = y_new − y and bspl = h k_1 − ydiff: r_1 = y, r_2 = ydiff,
/// r_3 = bspl, r_4 = ydiff − h k_7 − bspl, r_5 = h Σ_j d_j k_j.
#[inline(always)]
fn form_dense(cont: &mut [f64], core: &ErkCore<7>, h: f64) {
    let n = core.dim;
    let (c0, rest) = cont.split_at_mut(n);
    let (c1, rest) = rest.split_at_mut(n);
    let (c2, rest) = rest.split_at_mut(n);
    let (c3, c4) = rest.split_at_mut(n);
    let k = &core.k;
    // r_5 first: it reads k_1 from r_3's place.
    let mut ks = stage_slices::<7>(k, n);
    ks[0] = c2;
    combine_stages(c4, None, h, &D, ks, n);
    let k7 = &k[6 * n..7 * n];
    let y_new = &core.y_new[..n];
    for ((((y, y_new), k7), r2), (r3, r4)) in c0
        .iter()
        .zip(y_new)
        .zip(k7)
        .zip(c1.iter_mut())
        .zip(c2.iter_mut().zip(c3.iter_mut()))
    {
        let k1 = *r3;
        let ydiff = y_new - y;
        let bspl = h * k1 - ydiff;
        *r2 = ydiff;
        *r3 = bspl;
        *r4 = ydiff - h * k7 - bspl;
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
        self.dense = DenseState::Formed;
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
        let (deferred, dense) = (self.deferred, &mut self.dense);
        if *dense == DenseState::Pending {
            // The trials overwrite the stages it would be formed from.
            *dense = DenseState::Lost;
        }
        self.core.step::<Self>(
            sys,
            t,
            y,
            t_end,
            stats,
            |core, y, h| core.standard_error::<Self>(y, h),
            |_sys, core, t, y, h| {
                keep_for_dense(cont, core, y);
                if deferred {
                    // Formed only if asked for (prepare_dense_output).
                    *dense = DenseState::Pending;
                } else {
                    form_dense(cont, core, h);
                    *dense = DenseState::Formed;
                }
                *t_old = t;
                *h_last = h;
                Ok(())
            },
        )
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.core.check_len("dense output", out.len())?;
        if self.dense != DenseState::Formed {
            // Deferred and not prepared: refuse rather than answer with
            // coefficients that are not formed.
            return Err(OdeError::DenseOutputUnavailable);
        }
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
        (self.dense == DenseState::Formed && self.h_last != 0.0).then_some(Interpolant {
            t_start: self.t_old,
            h: self.h_last,
            kind: InterpolantKind::Dopri5,
            coefficients: &self.cont,
        })
    }

    fn defer_dense_output(&mut self) -> bool {
        self.deferred = true;
        true
    }

    fn prepare_dense_output(&mut self, _sys: &mut dyn OdeSystem) -> Result<(), OdeError> {
        if self.dense == DenseState::Pending {
            form_dense(&mut self.cont, &self.core, self.h_last);
            self.dense = DenseState::Formed;
        }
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
