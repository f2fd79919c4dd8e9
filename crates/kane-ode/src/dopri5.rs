//! Dormand–Prince 5(4) (DOPRI5) with FSAL, PI step-size control and its
//! continuous extension: the tableau plus the dense output; the adaptive
//! loop is shared with the other embedded pairs (`erk.rs`).
//!
//! The Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, Table II.5.2) is public as [`TABLEAU`] and as the
//! arrays [`C`], [`A`], [`B`], [`B_HAT`], [`E`] and the dense-output
//! coefficients [`D`], so that its order conditions can be checked.

// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::control::{Landing, PiController, Tolerances};
use super::erk::{CoreOptions, ErkCore, ErkMethod};
use super::interpolant::{Interpolant, InterpolantKind, eval_into};
use super::tableau::{Tableau, pad_rows};
use super::{OdeError, OdeSystem, Stats, Stepper, buffer::zeros};

/// Nodes c_i of the seven stages (c_6 = c_7 = 1).
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Runge–Kutta matrix a_ij (row i = stage, j < i). Row 7 equals [`B`]:
/// the last stage is evaluated at the new solution (first same as last).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Weights b_i of the fifth-order solution that is propagated (local
/// extrapolation).
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Weights b̂_i of the embedded fourth-order solution.
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Error weights e_i = b_i − b̂_i, as in Hairer's DOPRI5 (kept separately
/// rather than subtracted at run time, to avoid cancellation).
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Hairer's dense-output coefficients d_i of the DOPRI5 continuous extension.
///
/// With θ = (t − t_n)/h, the fourth-order interpolant is
///
/// y(t_n + θh) = y_n + θ Δ + θ(1−θ) (h k_1 − Δ)
///   + θ²(1−θ) (Δ − h k_7 − (h k_1 − Δ)) + θ²(1−θ)² h Σ d_i k_i,
///
/// where Δ = y_{n+1} − y_n and k_1, k_7 are f at the *start* and the end of
/// the step, which is why these terms are formed before the FSAL swap.
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The DOPRI5 tableau (7 stages, FSAL) with its dense-output weights [`D`].
pub const TABLEAU: Tableau<7, [f64; 7]> = Tableau {
    c: C,
    a: pad_rows(A),
    b: B,
    b_hat: B_HAT,
    e: E,
    order: 5,
    embedded_order: 4,
    fsal: true,
    dense: D,
};

/// Step-size exponent 1/(q+1) of the fourth-order error estimate.
const ERROR_EXPONENT: f64 = 0.2;

/// Weight of β in the controller's α = 1/5 − 0.75 β (Hairer's DOPRI5).
const BETA_WEIGHT: f64 = 0.75;

/// Options of [`Dopri5`] (alias [`Rk45Options`]).
///
/// Defaults: tolerances of [`Tolerances::default`] (rtol 1e-3, atol 1e-6),
/// automatic initial step (Hairer's heuristic), `h_min = 0` (only the
/// round-off floor 10·eps·|t| applies), `h_max = ∞` (as SciPy; MATLAB's
/// `ode45` uses a tenth of the span, set `h_max` for that), the DOPRI5
/// controller of [`PiController::default`]. The maximum number of steps is
/// a setting of the driver, [`Integrator::max_steps`](super::Integrator::max_steps).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dopri5Options {
    /// Error tolerances.
    pub tol: Tolerances,
    /// First step size (positive; its sign follows the direction of
    /// integration). `None` chooses it automatically.
    pub h_init: Option<f64>,
    /// Smallest step size the controller may ask for (≥ 0); asking for less
    /// is an [`OdeError::StepSizeTooSmall`]. The last step, shortened to land
    /// on `t_end`, is exempt.
    pub h_min: f64,
    /// Largest step size (> 0, may be infinite).
    #[cfg_attr(feature = "serde", serde(with = "crate::control::serde_unbounded"))]
    pub h_max: f64,
    /// Step-size controller.
    pub controller: PiController,
    /// How the last step lands on `t_end` (default
    /// [`Landing::StretchOrSplit`]).
    pub landing: Landing,
}

/// The options' historical name, kept for existing code and the seed's users.
pub type Rk45Options = Dopri5Options;

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            tol: Tolerances::default(),
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            controller: PiController::default(),
            landing: Landing::StretchOrSplit,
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
            tol,
            h_init,
            h_min,
            h_max,
            controller,
            landing,
        } = options;
        let core = ErkCore::new(
            "Rk45",
            dim,
            CoreOptions {
                tol,
                h_init,
                h_min,
                h_max,
                controller,
                landing,
            },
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

    /// State dimension the stepper was created for.
    pub fn dim(&self) -> usize {
        self.core.dim
    }

    /// The relative tolerance in force (the one given, or 100·eps if it was
    /// smaller).
    pub fn rtol(&self) -> f64 {
        self.core.weights.rtol
    }

    /// Signed size of the next step attempt (0 before [`Stepper::init`]).
    pub fn next_step_size(&self) -> f64 {
        self.core.h
    }

    /// Start time and signed size of the last accepted step (size 0 before
    /// the first one).
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.h_last)
    }
}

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
