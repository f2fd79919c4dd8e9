//! The classical fixed-step fourth-order Runge–Kutta method.

use crate::buffer::{check_len, eval_checked, zeros};
use crate::interpolant::{Interpolant, InterpolantKind, eval_into};
use crate::{OdeError, OdeSystem, Stats, Stepper};

/// How [`Rk4`] chooses its fixed step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Rk4Step {
    /// This step size (> 0), adjusted so that equal steps land on `t_end`:
    /// with q = |t_end − t0| / h, the span is cut into n = max(1, ⌈q⌉) steps,
    /// except that a q within 1e-9·max(q, 1) of an integer m (a relative
    /// tolerance) gives n = max(1, m), so that h = 0.1 on [0, 1] gives 10
    /// steps, not 11. The step |t_end − t0| / n is then at most h, or, when q
    /// was rounded down, larger than h by a relative 1e-9 at most (a factor
    /// 1/(1 − 1e-9)).
    ///
    /// [`Stepper::init`] fails with [`OdeError::FixedStepTooSmall`] if n is not
    /// finite or the step is below 4·eps·max(|t0|, |t_end|) (about 2^−50
    /// of the largest time), where the times t0 + k·h no longer advance
    /// reliably in floating point.
    Size(f64),
    /// This number of equal steps (> 0) over the span (subject to the same
    /// resolution limit as [`Size`](Self::Size)).
    Steps(usize),
}

/// Classical Runge–Kutta method of order 4 with fixed, equal steps
/// (step k ends at t0 + k·h, computed from t0, so that round-off does not
/// accumulate in t; each step uses the exact difference of its end times):
///
/// k₁ = f(t, y), k₂ = f(t + h/2, y + h/2 k₁), k₃ = f(t + h/2, y + h/2 k₂),
/// k₄ = f(t + h, y + h k₃), y_new = y + h/6 (k₁ + 2k₂ + 2k₃ + k₄).
///
/// f(t_new, y_new) is evaluated at the end of each step and reused as the
/// next k₁, so a step costs 4 evaluations; it also gives the dense output, the
/// cubic Hermite interpolant through (y, f) at both ends of the step (third
/// order). There is no error control: a non-finite stage is an
/// [`OdeError::NonFiniteDerivative`] at once.
#[derive(Debug, Clone)]
pub struct Rk4 {
    dim: usize,
    spec: Rk4Step,
    /// Signed step size, set by `init`.
    h: f64,
    /// The grid set up by `init`: start, end, number of steps, steps taken
    /// and the time reached (the `t` the next step is expected from).
    grid_t0: f64,
    grid_t_end: f64,
    grid_n: f64,
    grid_k: f64,
    grid_t: f64,
    /// f at the current state (the next step's k₁).
    f: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    y_stage: Vec<f64>,
    /// Hermite data of the last step, contiguous: the state and the
    /// derivative at its start, the state and the derivative at its end.
    herm: Vec<f64>,
    t_old: f64,
    h_last: f64,
    f_valid: bool,
    initialized: bool,
}

impl Rk4 {
    /// Creates a stepper for states of `dim` components.
    ///
    /// # Errors
    /// [`OdeError::InvalidStepSize`] for a step size that is not finite and
    /// positive, or zero steps; [`OdeError::DimensionTooLarge`] if the buffers
    /// for `dim` components cannot be allocated.
    pub fn new(dim: usize, step: Rk4Step) -> Result<Self, OdeError> {
        match step {
            Rk4Step::Size(h) if !(h.is_finite() && h > 0.0) => {
                return Err(OdeError::InvalidStepSize {
                    name: "h",
                    value: h,
                });
            }
            Rk4Step::Steps(0) => {
                return Err(OdeError::InvalidStepSize {
                    name: "steps",
                    value: 0.0,
                });
            }
            _ => {}
        }
        let z = || zeros("Rk4", dim, 1);
        Ok(Self {
            dim,
            spec: step,
            h: 0.0,
            grid_t0: 0.0,
            grid_t_end: 0.0,
            grid_n: 0.0,
            grid_k: 0.0,
            grid_t: 0.0,
            f: z()?,
            k2: z()?,
            k3: z()?,
            k4: z()?,
            y_stage: z()?,
            herm: zeros("Rk4", dim, 4)?,
            t_old: 0.0,
            h_last: 0.0,
            f_valid: false,
            initialized: false,
        })
    }

    /// Signed step size chosen for the current span (0 before
    /// [`Stepper::init`]).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    fn check_len(&self, what: &'static str, len: usize) -> Result<(), OdeError> {
        check_len(what, self.dim, len)
    }

    fn eval(sys: &mut dyn OdeSystem, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), OdeError> {
        match eval_checked(sys, t, y, out)? {
            None => Ok(()),
            Some((index, value)) => Err(OdeError::NonFiniteDerivative { t, index, value }),
        }
    }
}

impl Stepper for Rk4 {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.check_len("y0", y0.len())?;
        let span = t_end - t0;
        let (name, value, n) = match self.spec {
            Rk4Step::Steps(n) => ("steps", n as f64, n as f64),
            Rk4Step::Size(h) => {
                let q = span.abs() / h;
                let n = if (q - q.round()).abs() <= 1e-9 * q.max(1.0) {
                    q.round()
                } else {
                    q.ceil()
                };
                ("h", h, n.max(1.0))
            }
        };
        let h = span / n;
        // Times t0 + k h are computed to within 1.5 eps max(|t0|, |t_end|);
        // a step above twice that keeps them strictly increasing. (A span of
        // zero needs no step.)
        let h_min = 4.0 * f64::EPSILON * t0.abs().max(t_end.abs());
        if span != 0.0 && !(n.is_finite() && h.abs() >= h_min) {
            return Err(OdeError::FixedStepTooSmall {
                name,
                value,
                t0,
                t_end,
                steps: n,
                h,
                h_min,
            });
        }
        self.h = h;
        self.grid_t0 = t0;
        self.grid_t_end = t_end;
        self.grid_n = n;
        self.grid_k = 0.0;
        self.grid_t = t0;
        Self::eval(sys, t0, y0, &mut self.f)?;
        self.f_valid = true;
        let n = self.dim;
        self.herm[..n].copy_from_slice(y0);
        self.herm[2 * n..3 * n].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
        self.initialized = true;
        Ok(())
    }

    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        _stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        self.check_len("y", y.len())?;
        if t == t_end {
            return Ok(t);
        }
        // Off the grid of the last `init` (a new span, or a step from
        // another time): set up a grid from here.
        if !self.initialized || t != self.grid_t || t_end != self.grid_t_end {
            self.init(sys, t, y, t_end)?;
        }
        if !self.f_valid {
            Self::eval(sys, t, y, &mut self.f)?;
            self.f_valid = true;
        }
        // Step k ends at t0 + k h, the last one exactly at t_end; the step
        // is the difference of representable times, so that the state and
        // the time advance together.
        let k = self.grid_k + 1.0;
        let t_new = if k >= self.grid_n {
            t_end
        } else {
            self.grid_t0 + k * self.h
        };
        let h = t_new - t;
        let th = t + 0.5 * h;
        let axpy = |out: &mut [f64], y: &[f64], a: f64, k: &[f64]| {
            for ((o, y), k) in out.iter_mut().zip(y).zip(k) {
                *o = y + a * k;
            }
        };
        axpy(&mut self.y_stage, y, 0.5 * h, &self.f);
        Self::eval(sys, th, &self.y_stage, &mut self.k2)?;
        axpy(&mut self.y_stage, y, 0.5 * h, &self.k2);
        Self::eval(sys, th, &self.y_stage, &mut self.k3)?;
        axpy(&mut self.y_stage, y, h, &self.k3);
        Self::eval(sys, t_new, &self.y_stage, &mut self.k4)?;
        let n = self.dim;
        self.herm[..n].copy_from_slice(y);
        self.herm[n..2 * n].copy_from_slice(&self.f);
        for (i, yi) in y.iter_mut().enumerate() {
            *yi += h / 6.0 * (self.f[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        Self::eval(sys, t_new, y, &mut self.f)?;
        self.herm[2 * n..3 * n].copy_from_slice(y);
        self.herm[3 * n..].copy_from_slice(&self.f);
        self.t_old = t;
        self.h_last = h;
        self.grid_k = k;
        self.grid_t = t_new;
        Ok(t_new)
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.check_len("dense output", out.len())?;
        if self.h_last == 0.0 {
            let n = self.dim;
            out.copy_from_slice(&self.herm[2 * n..3 * n]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Hermite,
            self.t_old,
            self.h_last,
            &self.herm,
            t,
            out,
        );
        Ok(())
    }

    fn interpolant(&self) -> Option<Interpolant<'_>> {
        (self.h_last != 0.0).then_some(Interpolant {
            t_start: self.t_old,
            h: self.h_last,
            kind: InterpolantKind::Hermite,
            coefficients: &self.herm,
        })
    }

    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        self.check_len("y", y.len())?;
        Self::eval(sys, t, y, &mut self.f)?;
        self.f_valid = true;
        Ok(())
    }
}
