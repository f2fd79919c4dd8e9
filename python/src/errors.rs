//! The exception hierarchy: `kane.Error` and one subclass per layer of the
//! library's [`kane::Error`], each carrying the library's message.

use std::cell::RefCell;

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

create_exception!(
    kane,
    Error,
    PyException,
    "Base class of the errors kane reports (a subclass per layer)."
);
create_exception!(
    kane,
    BuildError,
    Error,
    "A model's description is invalid (mass, inertia, axis, names, topology)."
);
create_exception!(
    kane,
    EvalError,
    Error,
    "Evaluating a built model failed (non-finite state, zero quaternion, singular mass matrix, a callback's failure)."
);
create_exception!(
    kane,
    OdeError,
    Error,
    "The integrator refused its input or could not proceed (tolerances, step size, output times)."
);
create_exception!(
    kane,
    UrdfError,
    Error,
    "A URDF file cannot be loaded (the element at fault is named)."
);
create_exception!(kane, ConstraintError, Error, "A motion constraint failed.");
create_exception!(
    kane,
    ImpactError,
    Error,
    "A rigid impact, a joint limit or a run with impacts failed (a bad coefficient or limit, no Coulomb solution, an impulse iteration that did not converge)."
);

thread_local! {
    /// The Python exception raised by a user callback (force element or
    /// prescribed motion) during the current evaluation on this thread: the
    /// library sees only that the callback failed, the binding re-raises the
    /// original as the `__cause__` of the library's error.
    static PENDING: RefCell<Option<PyErr>> = const { RefCell::new(None) };
}

/// Keeps `err` to be chained to the library error it causes.
pub fn stash(err: PyErr) {
    PENDING.with(|p| *p.borrow_mut() = Some(err));
}

/// Drops a kept callback error (a worker thread of a batch).
pub fn clear_pending() {
    PENDING.with(|p| p.borrow_mut().take());
}

/// The Python exception for a library error, chained to a pending callback
/// exception if there is one.
pub fn to_py(err: kane::Error) -> PyErr {
    let msg = err.to_string();
    let e = match err {
        kane::Error::Build(_) => BuildError::new_err(msg),
        kane::Error::Eval(_) => EvalError::new_err(msg),
        kane::Error::Constraint(_) => ConstraintError::new_err(msg),
        kane::Error::Urdf(_) => UrdfError::new_err(msg),
        kane::Error::Ode(_) => OdeError::new_err(msg),
        kane::Error::Impact(_) => ImpactError::new_err(msg),
        _ => Error::new_err(msg),
    };
    if let Some(cause) = PENDING.with(|p| p.borrow_mut().take()) {
        Python::attach(|py| e.set_cause(py, Some(cause)));
    }
    e
}

/// [`to_py`] for anything that converts into a [`kane::Error`].
pub fn py_err(err: impl Into<kane::Error>) -> PyErr {
    to_py(err.into())
}

/// A `ValueError` with `msg` (the binding's own checks: shapes, dtypes,
/// names, option strings).
pub fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<Error>())?;
    m.add("BuildError", py.get_type::<BuildError>())?;
    m.add("EvalError", py.get_type::<EvalError>())?;
    m.add("OdeError", py.get_type::<OdeError>())?;
    m.add("UrdfError", py.get_type::<UrdfError>())?;
    m.add("ConstraintError", py.get_type::<ConstraintError>())?;
    m.add("ImpactError", py.get_type::<ImpactError>())?;
    Ok(())
}
