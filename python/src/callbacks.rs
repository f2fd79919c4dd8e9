//! Force elements and prescribed motions that come from Python: the joint
//! forces `tau` of a call, and user callables (slow: each call takes the GIL).

use std::cell::Cell;

use kane::motion::{MotionSample, PrescribedMotion};
use kane::{EvalError, ForceAccumulator, ForceElement, Kinematics};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::stash;

thread_local! {
    /// The joint forces of the evaluation running on this thread: a pointer
    /// to `nu` values, or null for none. Set by [`TauGuard`] around one call.
    static TAU: Cell<(*const f64, usize)> = const { Cell::new((std::ptr::null(), 0)) };
}

/// Sets the joint forces read by [`JointTorques`] on this thread for as
/// long as it lives, then restores the previous ones (a callback may
/// evaluate another model inside an evaluation).
pub struct TauGuard {
    previous: (*const f64, usize),
}

impl TauGuard {
    /// `tau` for the evaluations until the guard drops (`None`: no forces).
    pub fn new(tau: Option<&[f64]>) -> TauGuard {
        let value = tau.map_or((std::ptr::null(), 0), |t| (t.as_ptr(), t.len()));
        TauGuard {
            previous: TAU.with(|c| c.replace(value)),
        }
    }
}

impl Drop for TauGuard {
    fn drop(&mut self) {
        TAU.with(|c| c.set(self.previous));
    }
}

/// The `tau` argument of `udot`, `udot_batch`, ...: generalized forces, one
/// per speed, added to the generalized active forces. Every model the
/// binding builds carries it as its last force element; without a `tau` it
/// adds nothing (not even a zero), so results equal the model without it.
#[derive(Debug, Clone, Copy)]
pub struct JointTorques;

impl ForceElement for JointTorques {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let (ptr, n) = TAU.with(|c| c.get());
        if ptr.is_null() || n != kin.model().nu() {
            return Ok(());
        }
        // SAFETY: the pointer was set by a live `TauGuard` from a slice of `n`
        // values that outlives the evaluation (the guard drops after it).
        let tau = unsafe { std::slice::from_raw_parts(ptr, n) };
        for (r, &value) in tau.iter().enumerate() {
            forces.add_generalized_force(r, value)?;
        }
        Ok(())
    }

    /// The joint forces are inputs, constant in the state: no stiffness,
    /// no damping (`∂(du/dt)/∂τ` carries their effect).
    fn add_derivatives(
        &self,
        _kin: &Kinematics<'_>,
        _d: &mut kane::ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }

    /// Inputs, held fixed by `∂/∂t` (`dudot_dt` is at fixed `tau`).
    fn add_time_derivative(
        &self,
        _kin: &Kinematics<'_>,
        _d: &mut kane::ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }
}

/// A force element written in Python: `f(t, q, u) -> generalized forces`
/// (an array of length nu, added to the generalized active forces).
#[derive(Debug)]
pub struct PyForce {
    /// The callable.
    pub f: Py<PyAny>,
}

fn callback_failed(what: &str) -> EvalError {
    EvalError::InvalidParameter {
        context: format!("Python {what}"),
        name: "callback",
        value: f64::NAN,
        reason: "the callable raised an exception or returned a wrong value (see __cause__)",
    }
}

impl ForceElement for PyForce {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let nu = kin.model().nu();
        let values = Python::attach(|py| -> PyResult<Vec<f64>> {
            let q = PyArray1::from_slice(py, kin.q());
            let u = PyArray1::from_slice(py, kin.u());
            let r = self.f.call1(py, (kin.time(), q, u))?;
            arrays::vec(r.bind(py), "force callback result", nu)
        });
        match values {
            Ok(v) => {
                for (r, x) in v.into_iter().enumerate() {
                    forces.add_generalized_force(r, x)?;
                }
                Ok(())
            }
            Err(e) => {
                stash(e);
                Err(callback_failed("force element"))
            }
        }
    }
}

/// A prescribed motion written in Python: `f(t) -> (q, dq/dt, d²q/dt²)`,
/// or `(q, dq/dt, d²q/dt², d³q/dt³)` to give its jerk too (which the time
/// derivatives of the dynamics need; with three values their `dtau_dt` is
/// unavailable, naming the joint). A failing callable gives a NaN sample
/// (or jerk), which the library refuses (`EvalError`, with the Python
/// exception as its cause).
#[derive(Debug)]
pub struct PyMotion {
    /// The callable.
    pub f: Py<PyAny>,
}

impl PyMotion {
    /// The callable's 3 or 4 values at `t`, or NaNs (the exception stashed).
    fn values(&self, t: f64) -> ([f64; 4], bool) {
        let r = Python::attach(|py| -> PyResult<Vec<f64>> {
            let v: Vec<f64> = self.f.call1(py, (t,))?.extract(py)?;
            if v.len() == 3 || v.len() == 4 {
                Ok(v)
            } else {
                Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "a prescribed motion callable returns (q, dq/dt, d2q/dt2[, d3q/dt3]), not {} values",
                    v.len()
                )))
            }
        });
        match r {
            Ok(v) => (
                [v[0], v[1], v[2], v.get(3).copied().unwrap_or(f64::NAN)],
                v.len() == 4,
            ),
            Err(e) => {
                stash(e);
                ([f64::NAN; 4], true)
            }
        }
    }
}

impl PrescribedMotion for PyMotion {
    fn sample(&self, t: f64) -> MotionSample {
        let ([position, velocity, acceleration, _], _) = self.values(t);
        MotionSample {
            position,
            velocity,
            acceleration,
        }
    }

    /// The fourth value, if the callable returns one.
    fn jerk(&self, t: f64) -> Option<f64> {
        let ([.., jerk], given) = self.values(t);
        given.then_some(jerk)
    }
}
