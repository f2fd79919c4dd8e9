//! Dormand–Prince 5(4) with FSAL, PI step-size control and the DOPRI5
//! continuous extension.
//!
//! The Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, Table II.5.2) is public as [`C`], [`A`], [`B`],
//! [`B_HAT`], [`E`] and the dense-output coefficients [`D`], so that its order
//! conditions can be checked.

// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::{OdeSystem, Stats, Stepper, eval_checked, first_non_finite, zeros};
use crate::Error;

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

/// Order of the error estimate plus one: the controller exponent is 1/5.
const ERROR_EXPONENT: f64 = 0.2;

/// Consecutive trial steps with a non-finite stage tolerated before giving up.
const MAX_NON_FINITE_RETRIES: usize = 12;

/// Step-size factor applied after a trial step produced NaN or infinity.
const NON_FINITE_SHRINK: f64 = 0.25;

/// Absolute tolerance: one value for all components, or one per component.
#[derive(Debug, Clone, PartialEq)]
pub enum AbsTol {
    /// The same absolute tolerance for every component.
    Scalar(f64),
    /// One absolute tolerance per component (length = state dimension).
    PerComponent(Vec<f64>),
}

impl From<f64> for AbsTol {
    fn from(atol: f64) -> Self {
        AbsTol::Scalar(atol)
    }
}

impl From<Vec<f64>> for AbsTol {
    fn from(atol: Vec<f64>) -> Self {
        AbsTol::PerComponent(atol)
    }
}

impl From<&[f64]> for AbsTol {
    fn from(atol: &[f64]) -> Self {
        AbsTol::PerComponent(atol.to_vec())
    }
}

/// Relative and absolute error tolerances.
///
/// A step is accepted when the scaled RMS norm of the local error estimate
/// `err` is at most 1:
///
/// ‖err‖ = sqrt( (1/n) Σ_i ( err_i / (atol_i + rtol · max(|y_i|, |y_new,i|)) )² ).
///
/// Defaults, as MATLAB's `ode45` and SciPy's `solve_ivp`: `rtol = 1e-3`,
/// `atol = 1e-6`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance (default 1e-3). Must be finite and positive.
    pub rtol: f64,
    /// Absolute tolerance (default 1e-6 for every component). Must be finite
    /// and positive.
    pub atol: AbsTol,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-3,
            atol: AbsTol::Scalar(1e-6),
        }
    }
}

/// Parameters of the PI step-size controller (Hairer's DOPRI5, *Solving
/// ODEs I*, §II.4 and the code `dopri5.f`).
///
/// After a step of size h with error norm ‖err‖_n (and ‖err‖_{n−1} of the
/// previous accepted step), the next step is
///
/// h_new = h · clamp( safety · ‖err‖_n^{−α} · ‖err‖_{n−1}^{β}, fac_min, fac_max ),
/// α = 1/5 − 0.75 β,
///
/// and after a rejection the step is not allowed to grow on the next
/// accepted step. Defaults are DOPRI5's: safety 0.9, fac_min 0.2, fac_max 10,
/// β = 0.04.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiController {
    /// Safety factor in (0, 1] (default 0.9).
    pub safety: f64,
    /// Smallest step-size ratio h_new/h, in (0, 1] (default 0.2).
    pub fac_min: f64,
    /// Largest step-size ratio h_new/h, at least 1 (default 10).
    pub fac_max: f64,
    /// Weight β of the previous error, in [0, 0.2) (default 0.04; 0 gives the
    /// classical I controller).
    pub beta: f64,
}

impl Default for PiController {
    fn default() -> Self {
        Self {
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }
}

/// Options of [`Rk45`].
///
/// Defaults: tolerances of [`Tolerances::default`] (rtol 1e-3, atol 1e-6),
/// automatic initial step (Hairer's heuristic), `h_min = 0` (only the
/// round-off floor 10·eps·|t| applies), `h_max = ∞` (as SciPy; MATLAB's
/// `ode45` uses a tenth of the span, set `h_max` for that), the DOPRI5
/// controller of [`PiController::default`]. The maximum number of steps is
/// a setting of the driver, [`Integrator::max_steps`](super::Integrator::max_steps).
#[derive(Debug, Clone, PartialEq)]
pub struct Rk45Options {
    /// Error tolerances.
    pub tol: Tolerances,
    /// First step size (positive; its sign follows the direction of
    /// integration). `None` chooses it automatically.
    pub h_init: Option<f64>,
    /// Smallest step size the controller may ask for (≥ 0); asking for less
    /// is an [`Error::StepSizeTooSmall`]. The last step, shortened to land on
    /// `t_end`, is exempt.
    pub h_min: f64,
    /// Largest step size (> 0, may be infinite).
    pub h_max: f64,
    /// Step-size controller.
    pub controller: PiController,
}

impl Default for Rk45Options {
    fn default() -> Self {
        Self {
            tol: Tolerances::default(),
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            controller: PiController::default(),
        }
    }
}

/// Dormand–Prince 5(4) adaptive stepper (the method of MATLAB's `ode45`,
/// SciPy's `RK45` and Hairer's DOPRI5).
///
/// Each step evaluates f six times (the seventh stage is the first stage of
/// the next step: FSAL). The fifth-order solution is propagated; the
/// difference to the embedded fourth-order one estimates the local error,
/// measured in the norm of [`Tolerances`]. Step sizes follow the
/// [`PiController`]. A stage that is NaN or infinite rejects the trial step
/// and shrinks h by 4 (after 12 such retries in a row, or when h would fall
/// below the minimum because of them, the integration fails with
/// [`Error::NonFiniteDerivative`] at the time of the bad stage), so a bad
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
/// allocated once in [`Rk45::new`]; steps do not allocate.
#[derive(Debug, Clone)]
pub struct Rk45 {
    dim: usize,
    rtol: f64,
    atol: Vec<f64>,
    h_init: Option<f64>,
    h_min: f64,
    h_max: f64,
    ctrl: PiController,
    /// Stages k_1..k_7, contiguous, `dim` each.
    k: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense-output coefficient vectors r_1..r_5, contiguous.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
    /// Signed size of the next step attempt.
    h: f64,
    /// ‖err‖^β of the last accepted step (the PI controller's memory).
    err_old_beta: f64,
    last_rejected: bool,
    f_valid: bool,
    initialized: bool,
}

/// Outcome of one trial step.
enum Trial {
    /// All stages finite; the error norm.
    Done(f64),
    /// A stage was not finite: time of the stage, component, value.
    NonFinite(f64, usize, f64),
}

impl Rk45 {
    /// Creates a stepper for states of `dim` components, validating the
    /// options.
    ///
    /// # Errors
    /// [`Error::InvalidTolerance`] for a non-finite or non-positive `rtol` or
    /// `atol` entry, [`Error::StateLength`] for a per-component `atol` of the
    /// wrong length, [`Error::InvalidStepSize`] for a bad `h_init`, `h_min` or
    /// `h_max`, [`Error::StepBounds`] if `h_min > h_max`, and
    /// [`Error::InvalidParameter`] for controller parameters out of range,
    /// and [`Error::DimensionTooLarge`] if the buffers for `dim` components
    /// cannot be allocated.
    pub fn new(dim: usize, options: Rk45Options) -> Result<Self, Error> {
        let Rk45Options {
            tol,
            h_init,
            h_min,
            h_max,
            controller,
        } = options;
        if !(tol.rtol.is_finite() && tol.rtol > 0.0) {
            return Err(Error::InvalidTolerance {
                name: "rtol",
                index: 0,
                value: tol.rtol,
            });
        }
        let atol = match tol.atol {
            AbsTol::Scalar(a) => {
                let mut v = zeros("Rk45", dim, 1)?;
                v.fill(a);
                v
            }
            AbsTol::PerComponent(v) => {
                if v.len() != dim {
                    return Err(Error::StateLength {
                        what: "atol",
                        expected: dim,
                        found: v.len(),
                    });
                }
                v
            }
        };
        if let Some(i) = atol.iter().position(|a| !(a.is_finite() && *a > 0.0)) {
            return Err(Error::InvalidTolerance {
                name: "atol",
                index: i,
                value: atol[i],
            });
        }
        if let Some(h) = h_init
            && !(h.is_finite() && h > 0.0)
        {
            return Err(Error::InvalidStepSize {
                name: "h_init",
                value: h,
            });
        }
        if !(h_min.is_finite() && h_min >= 0.0) {
            return Err(Error::InvalidStepSize {
                name: "h_min",
                value: h_min,
            });
        }
        if h_max.is_nan() || h_max <= 0.0 {
            return Err(Error::InvalidStepSize {
                name: "h_max",
                value: h_max,
            });
        }
        if h_min > h_max {
            return Err(Error::StepBounds { h_min, h_max });
        }
        let bad = |name: &'static str, value: f64, reason: &'static str| {
            Err(Error::InvalidParameter {
                context: "Rk45 step-size controller".to_string(),
                name,
                value,
                reason,
            })
        };
        let PiController {
            safety,
            fac_min,
            fac_max,
            beta,
        } = controller;
        if !(safety > 0.0 && safety <= 1.0) {
            return bad("safety", safety, "must lie in (0, 1]");
        }
        if !(fac_min > 0.0 && fac_min <= 1.0) {
            return bad("fac_min", fac_min, "must lie in (0, 1]");
        }
        if !(fac_max.is_finite() && fac_max >= 1.0) {
            return bad("fac_max", fac_max, "must be finite and at least 1");
        }
        if !(0.0..0.2).contains(&beta) {
            return bad("beta", beta, "must lie in [0, 0.2)");
        }
        Ok(Self {
            dim,
            rtol: tol.rtol,
            atol,
            h_init,
            h_min,
            h_max,
            ctrl: controller,
            k: zeros("Rk45", dim, 7)?,
            y_stage: zeros("Rk45", dim, 1)?,
            y_new: zeros("Rk45", dim, 1)?,
            cont: zeros("Rk45", dim, 5)?,
            t_old: 0.0,
            h_last: 0.0,
            h: 0.0,
            err_old_beta: 1e-4f64.powf(controller.beta),
            last_rejected: false,
            f_valid: false,
            initialized: false,
        })
    }

    /// State dimension the stepper was created for.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Signed size of the next step attempt (0 before [`Stepper::init`]).
    pub fn next_step_size(&self) -> f64 {
        self.h
    }

    /// Start time and signed size of the last accepted step (size 0 before
    /// the first one).
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.h_last)
    }

    fn check_len(&self, what: &'static str, len: usize) -> Result<(), Error> {
        if len != self.dim {
            return Err(Error::StateLength {
                what,
                expected: self.dim,
                found: len,
            });
        }
        Ok(())
    }

    /// Evaluates k_1 = f(t, y), failing at `t` if it is not finite.
    fn eval_k1<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), Error> {
        let n = self.dim;
        if let Some((index, value)) = eval_checked(sys, t, y, &mut self.k[..n])? {
            return Err(Error::NonFiniteDerivative { t, index, value });
        }
        self.f_valid = true;
        Ok(())
    }

    /// Scaled RMS norm of `v` with weights atol_i + rtol·|y_i|.
    fn norm_y(&self, v: &[f64], y: &[f64]) -> f64 {
        if self.dim == 0 {
            return 0.0;
        }
        let s: f64 = v
            .iter()
            .zip(y)
            .zip(&self.atol)
            .map(|((v, y), a)| {
                let r = v / (a + self.rtol * y.abs());
                r * r
            })
            .sum();
        (s / self.dim as f64).sqrt()
    }

    /// Hairer's initial step size (unsigned), with k_1 = f(t0, y0) already
    /// in place. Uses k_2 and `y_stage` as scratch.
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<f64, Error> {
        // Keep the probe, and the step, inside the span and under h_max.
        let cap = self.h_max.min((t_end - t0).abs());
        if let Some(h) = self.h_init {
            return Ok(h.min(cap));
        }
        let n = self.dim;
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let d0 = self.norm_y(y0, y0);
        let d1 = self.norm_y(&self.k[..n], y0);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(cap);
        // Explicit Euler probe; a non-finite probe derivative shrinks h0.
        let mut tries = 0;
        loop {
            let (k1, rest) = self.k.split_at_mut(n);
            for ((ys, y), f) in self.y_stage.iter_mut().zip(y0).zip(k1.iter()) {
                *ys = y + dir * h0 * f;
            }
            let t1 = t0 + dir * h0;
            match eval_checked(sys, t1, &self.y_stage, &mut rest[..n])? {
                None => break,
                Some((index, value)) => {
                    tries += 1;
                    if tries >= MAX_NON_FINITE_RETRIES {
                        return Err(Error::NonFiniteDerivative {
                            t: t1,
                            index,
                            value,
                        });
                    }
                    h0 *= NON_FINITE_SHRINK;
                }
            }
        }
        let mut s = 0.0;
        for i in 0..n {
            let r = (self.k[n + i] - self.k[i]) / (self.atol[i] + self.rtol * y0[i].abs());
            s += r * r;
        }
        let d2 = if n == 0 {
            0.0
        } else {
            (s / n as f64).sqrt() / h0
        };
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).powf(ERROR_EXPONENT)
        };
        Ok((100.0 * h0).min(h1).min(cap))
    }

    /// One trial step of signed size `h` from (t, y) to `t_new`; leaves the
    /// stages in `k` and the fifth-order solution in `y_new`.
    fn trial<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
        t_new: f64,
    ) -> Result<Trial, Error> {
        let n = self.dim;
        for s in 1..7 {
            let (done, rest) = self.k.split_at_mut(s * n);
            let target = if s == 6 {
                &mut self.y_new
            } else {
                &mut self.y_stage
            };
            for i in 0..n {
                let mut acc = 0.0;
                for (j, a) in A[s][..s].iter().enumerate() {
                    acc += a * done[j * n + i];
                }
                target[i] = y[i] + h * acc;
            }
            // c_6 = c_7 = 1: evaluate exactly at t_new (which may be t_end).
            let ts = if s >= 5 { t_new } else { t + C[s] * h };
            let ys = if s == 6 { &self.y_new } else { &self.y_stage };
            if let Some((index, value)) = eval_checked(sys, ts, ys, &mut rest[..n])? {
                return Ok(Trial::NonFinite(ts, index, value));
            }
        }
        if let Some((index, value)) = first_non_finite(&self.y_new) {
            return Ok(Trial::NonFinite(t_new, index, value));
        }
        if n == 0 {
            return Ok(Trial::Done(0.0));
        }
        let mut s = 0.0;
        for i in 0..n {
            let mut e = 0.0;
            for (j, ej) in E.iter().enumerate() {
                e += ej * self.k[j * n + i];
            }
            let sc = self.atol[i] + self.rtol * y[i].abs().max(self.y_new[i].abs());
            let r = h * e / sc;
            s += r * r;
        }
        let err = (s / n as f64).sqrt();
        if !err.is_finite() {
            return Ok(Trial::NonFinite(t_new, 0, err));
        }
        Ok(Trial::Done(err))
    }

    /// Forms the dense-output coefficients of the accepted step from (t, y)
    /// with size h. Must run before the FSAL swap, which overwrites k_1.
    fn form_dense(&mut self, t: f64, y: &[f64], h: f64) {
        let n = self.dim;
        let (c0, rest) = self.cont.split_at_mut(n);
        let (c1, rest) = rest.split_at_mut(n);
        let (c2, rest) = rest.split_at_mut(n);
        let (c3, c4) = rest.split_at_mut(n);
        let k = &self.k;
        for i in 0..n {
            let ydiff = self.y_new[i] - y[i];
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
        self.t_old = t;
        self.h_last = h;
    }
}

impl Stepper for Rk45 {
    fn init<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), Error> {
        self.check_len("y0", y0.len())?;
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        self.eval_k1(sys, t0, y0)?;
        self.h = dir * self.initial_step(sys, t0, y0, t_end)?;
        self.err_old_beta = 1e-4f64.powf(self.ctrl.beta);
        self.last_rejected = false;
        // Before the first step, dense output returns y0.
        self.cont[..self.dim].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
        self.initialized = true;
        Ok(())
    }

    fn step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, Error> {
        self.check_len("y", y.len())?;
        if !self.initialized {
            self.init(sys, t, y, t_end)?;
        }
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
        let PiController {
            safety,
            fac_min,
            fac_max,
            beta,
        } = self.ctrl;
        let expo = ERROR_EXPONENT - 0.75 * beta;
        let mut non_finite = 0;
        // The last rejection's non-finite stage, if that was the reason.
        let mut last_bad = None;
        loop {
            let floor = self.h_min.max(10.0 * f64::EPSILON * t.abs());
            if self.h.is_nan() || self.h.abs() < floor || self.h.abs() < f64::MIN_POSITIVE {
                // Shrunk because f is not finite: that is the real cause.
                if let Some((t, index, value)) = last_bad {
                    return Err(Error::NonFiniteDerivative { t, index, value });
                }
                return Err(Error::StepSizeTooSmall {
                    t,
                    h: self.h,
                    h_min: floor,
                });
            }
            // Land exactly on t_end without a sliver step.
            let (h, t_new) = if r.abs() <= 1.1 * self.h.abs() {
                (r, t_end)
            } else if r.abs() < 2.0 * self.h.abs() {
                (0.5 * r, t + 0.5 * r)
            } else {
                (self.h, t + self.h)
            };
            match self.trial(sys, t, y, h, t_new)? {
                Trial::NonFinite(ts, index, value) => {
                    stats.rejected_steps += 1;
                    non_finite += 1;
                    if non_finite >= MAX_NON_FINITE_RETRIES {
                        return Err(Error::NonFiniteDerivative {
                            t: ts,
                            index,
                            value,
                        });
                    }
                    self.h = h * NON_FINITE_SHRINK;
                    self.last_rejected = true;
                    last_bad = Some((ts, index, value));
                }
                Trial::Done(err) => {
                    let fac11 = err.powf(expo);
                    if err <= 1.0 {
                        // PI controller: fac = h / h_new.
                        let fac = (fac11 / self.err_old_beta / safety)
                            .clamp(1.0 / fac_max, 1.0 / fac_min);
                        let mut h_new = (h / fac).abs();
                        if self.last_rejected {
                            h_new = h_new.min(h.abs());
                        }
                        self.h = h.signum() * h_new.min(self.h_max);
                        self.err_old_beta = err.max(1e-4).powf(beta);
                        self.last_rejected = false;
                        self.form_dense(t, y, h);
                        // FSAL: k_7 = f(t_new, y_new) is the next step's k_1.
                        let n = self.dim;
                        self.k.copy_within(6 * n..7 * n, 0);
                        y.copy_from_slice(&self.y_new);
                        return Ok(t_new);
                    }
                    stats.rejected_steps += 1;
                    self.last_rejected = true;
                    self.h = h / (fac11 / safety).min(1.0 / fac_min);
                    last_bad = None;
                }
            }
        }
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), Error> {
        self.check_len("dense output", out.len())?;
        let n = self.dim;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..n]);
            return Ok(());
        }
        let theta = (t - self.t_old) / self.h_last;
        let theta1 = 1.0 - theta;
        let c = &self.cont;
        for (i, o) in out.iter_mut().enumerate() {
            *o = c[i]
                + theta
                    * (c[n + i]
                        + theta1 * (c[2 * n + i] + theta * (c[3 * n + i] + theta1 * c[4 * n + i])));
        }
        Ok(())
    }

    fn state_modified<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), Error> {
        self.check_len("y", y.len())?;
        // The cached FSAL derivative belongs to the unmodified state.
        self.eval_k1(sys, t, y)
    }
}
