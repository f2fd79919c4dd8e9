//! The library's prescribed motions as Python values (picklable, evaluated
//! in Rust): `Sinusoid`, `OneMinusCos`, `Constant`, `Polynomial`.

use kane::motion::{Constant, OneMinusCos, Polynomial, PrescribedMotion, Sinusoid};
use pyo3::prelude::*;

fn sample(m: &dyn PrescribedMotion, t: f64) -> (f64, f64, f64) {
    let s = m.sample(t);
    (s.position, s.velocity, s.acceleration)
}

/// q(t) = amplitude sin(angular_frequency t + phase) + offset.
#[pyclass(module = "kane._kane", name = "Sinusoid", frozen)]
pub struct PySinusoid {
    /// Amplitude (rad or m).
    #[pyo3(get)]
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    #[pyo3(get)]
    pub angular_frequency: f64,
    /// Phase at t = 0, rad.
    #[pyo3(get)]
    pub phase: f64,
    /// Constant offset (rad or m).
    #[pyo3(get)]
    pub offset: f64,
}

#[pymethods]
impl PySinusoid {
    #[new]
    #[pyo3(signature = (amplitude, angular_frequency, phase = 0.0, offset = 0.0))]
    fn new(amplitude: f64, angular_frequency: f64, phase: f64, offset: f64) -> Self {
        PySinusoid {
            amplitude,
            angular_frequency,
            phase,
            offset,
        }
    }

    /// (q, dq/dt, d²q/dt²) at time t.
    fn sample(&self, t: f64) -> (f64, f64, f64) {
        let m = Sinusoid {
            amplitude: self.amplitude,
            angular_frequency: self.angular_frequency,
            phase: self.phase,
            offset: self.offset,
        };
        sample(&m, t)
    }

    fn __getnewargs__(&self) -> (f64, f64, f64, f64) {
        (
            self.amplitude,
            self.angular_frequency,
            self.phase,
            self.offset,
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.Sinusoid({:?}, {:?}, phase={:?}, offset={:?})",
            self.amplitude, self.angular_frequency, self.phase, self.offset
        )
    }
}

/// q(t) = amplitude (1 − cos(angular_frequency t)): starts at rest at zero.
#[pyclass(module = "kane._kane", name = "OneMinusCos", frozen)]
pub struct PyOneMinusCos {
    /// Amplitude (rad or m).
    #[pyo3(get)]
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    #[pyo3(get)]
    pub angular_frequency: f64,
}

#[pymethods]
impl PyOneMinusCos {
    #[new]
    fn new(amplitude: f64, angular_frequency: f64) -> Self {
        PyOneMinusCos {
            amplitude,
            angular_frequency,
        }
    }

    /// (q, dq/dt, d²q/dt²) at time t.
    fn sample(&self, t: f64) -> (f64, f64, f64) {
        let m = OneMinusCos {
            amplitude: self.amplitude,
            angular_frequency: self.angular_frequency,
        };
        sample(&m, t)
    }

    fn __getnewargs__(&self) -> (f64, f64) {
        (self.amplitude, self.angular_frequency)
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.OneMinusCos({:?}, {:?})",
            self.amplitude, self.angular_frequency
        )
    }
}

/// A coordinate held at a constant value (a locked joint).
#[pyclass(module = "kane._kane", name = "Constant", frozen)]
pub struct PyConstant {
    /// The value (rad or m).
    #[pyo3(get)]
    pub value: f64,
}

#[pymethods]
impl PyConstant {
    #[new]
    fn new(value: f64) -> Self {
        PyConstant { value }
    }

    /// (q, dq/dt, d²q/dt²) at time t.
    fn sample(&self, t: f64) -> (f64, f64, f64) {
        sample(&Constant(self.value), t)
    }

    fn __getnewargs__(&self) -> (f64,) {
        (self.value,)
    }

    fn __repr__(&self) -> String {
        format!("kane.Constant({:?})", self.value)
    }
}

/// q(t) = c0 + c1 t + c2 t² + ..., coefficients lowest degree first.
#[pyclass(module = "kane._kane", name = "Polynomial", frozen)]
pub struct PyPolynomial {
    /// Coefficients c0, c1, ...
    #[pyo3(get)]
    pub coefficients: Vec<f64>,
}

#[pymethods]
impl PyPolynomial {
    #[new]
    fn new(coefficients: Vec<f64>) -> Self {
        PyPolynomial { coefficients }
    }

    /// (q, dq/dt, d²q/dt²) at time t.
    fn sample(&self, t: f64) -> (f64, f64, f64) {
        sample(
            &Polynomial {
                coefficients: self.coefficients.clone(),
            },
            t,
        )
    }

    fn __getnewargs__(&self) -> (Vec<f64>,) {
        (self.coefficients.clone(),)
    }

    fn __repr__(&self) -> String {
        format!("kane.Polynomial({:?})", self.coefficients)
    }
}
