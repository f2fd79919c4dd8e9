//! `kane.rnea`, `kane.inverse_dynamics` and `kane.generalized_gravity`: the
//! library's O(n) recursive Newton-Euler inverse dynamics
//! (`Model::inverse_dynamics`, `Model::generalized_gravity`) from numpy
//! arrays.
//!
//! Each call evaluates on a workspace of its own (the model's serial one is
//! private to `kane.Model`'s methods): the call allocates it and the result
//! array, the recursion itself allocates nothing.

use kane::Workspace;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{new_vec, with_vec};
use crate::errors::py_err;
use crate::model::{PyModel, check_time};

/// `(tau, drive_forces)` as two new arrays.
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Runs the inverse dynamics and hands the view's (τ, drive forces) to `f`.
fn evaluate<'py, R>(
    model: &PyModel,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    udot: &Bound<'py, PyAny>,
    t: f64,
    f: impl FnOnce(&[f64], &[f64]) -> PyResult<R>,
) -> PyResult<R> {
    check_time(t, "t")?;
    let m = &model.model;
    let (nq, nu) = (m.nq(), m.nu());
    with_vec(q, "q", nq, |q| {
        with_vec(u, "u", nu, |u| {
            with_vec(udot, "udot", nu, |udot| {
                let mut ws = Workspace::new(m);
                let id = m.inverse_dynamics(&mut ws, t, q, u, udot).map_err(py_err)?;
                f(id.generalized_forces(), id.drive_forces())
            })
        })
    })
}

/// The generalized forces τ (length nu) the joint actuators must supply at
/// (t, q, u) so that du/dt = `udot` results: τ = M du/dt + C − F, with
/// every force element of the model (gravity included); the inverse of
/// `Model.udot`, i.e. `model.udot(q, u, t, tau=rnea(model, q, u, udot, t))`
/// returns `udot`. Prescribed joints move as prescribed at t (see
/// `inverse_dynamics` for their drive forces). A free joint's entries are
/// the world-component force, then the body-component torque about the body
/// origin. O(n) (recursive Newton-Euler).
#[pyfunction]
#[pyo3(signature = (model, q, u, udot, t = 0.0))]
pub fn rnea<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    udot: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let nu = model.model.nu();
    evaluate(&model, q, u, udot, t, |tau, _| {
        new_vec(py, nu, |out| {
            out.copy_from_slice(tau);
            Ok(())
        })
    })
}

/// `(tau, drive_forces)`: τ of `rnea`, and the force each prescribed
/// joint's drive exerts (N m or N, in the order of
/// `Model.prescribed_joint_names`), net of the joint force elements on it.
#[pyfunction]
#[pyo3(signature = (model, q, u, udot, t = 0.0))]
pub fn inverse_dynamics<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    udot: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<ArrayPair<'py>> {
    evaluate(&model, q, u, udot, t, |tau, drives| {
        Ok((
            PyArray1::from_slice(py, tau),
            PyArray1::from_slice(py, drives),
        ))
    })
}

/// The generalized gravity vector g(q) (length nu): the generalized forces
/// that hold the configuration q at rest against the model's gravity alone
/// (uniform or central gravity; no springs, dampers, loads or joint forces),
/// with u = 0, du/dt = 0 and every prescribed joint held at its position at
/// t. Pinocchio's `computeGeneralizedGravity` (with kane's free-joint
/// speeds: world-component force, body-component torque).
#[pyfunction]
#[pyo3(signature = (model, q, t = 0.0))]
pub fn generalized_gravity<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    check_time(t, "t")?;
    let m = &model.model;
    with_vec(q, "q", m.nq(), |q| {
        new_vec(py, m.nu(), |out| {
            let mut ws = Workspace::new(m);
            let g = m.generalized_gravity(&mut ws, t, q).map_err(py_err)?;
            out.copy_from_slice(g.generalized_forces());
            Ok(())
        })
    })
}

/// Registers the three functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rnea, m)?)?;
    m.add_function(wrap_pyfunction!(inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(generalized_gravity, m)?)?;
    Ok(())
}
