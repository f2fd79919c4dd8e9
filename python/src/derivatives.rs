//! `kane.inverse_dynamics_derivatives`, `kane.udot_derivatives` and
//! `kane.retract`: the library's exact (analytical, tangent-linear recursive
//! Newton-Euler) derivatives of the dynamics
//! (`Model::inverse_dynamics_derivatives`, `Model::udot_derivatives`) and the
//! retraction that is their chart of q (`Model::retract`), from numpy arrays.
//!
//! Each call evaluates on a workspace and a `DynamicsDerivatives` of its own
//! (allocated per call, as `kane.rnea`'s workspace); the derivative passes
//! themselves allocate nothing.

use kane::{DynamicsDerivatives, Workspace};
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{new_matrix, new_vec, with_vec};
use crate::callbacks::TauGuard;
use crate::errors::py_err;
use crate::model::{PyModel, check_time, with_tau};

/// A new `(nrows, ncols)` numpy array from a (column-major) matrix.
fn to_numpy<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (rows, cols) = m.shape();
    let mut data = Vec::with_capacity(rows * cols);
    for r in 0..rows {
        data.extend(m.row(r).iter().copied());
    }
    new_matrix(py, rows, cols, data)
}

/// A workspace and a derivatives buffer for `model`, or a typed error if
/// the buffer cannot be allocated.
fn buffers(model: &kane::Model) -> PyResult<(Workspace, DynamicsDerivatives)> {
    let d = DynamicsDerivatives::try_new(model).map_err(py_err)?;
    Ok((Workspace::new(model), d))
}

/// The exact derivatives of the inverse dynamics τ = M du/dt + C − F
/// (`kane.rnea`) at (t, q, u) and `udot`, as a dict of numpy arrays:
///
/// - ``tau`` (nu): τ itself (to round-off, `kane.rnea`'s);
/// - ``dtau_dq`` (nu x nu): ∂τ/∂δq, column c the derivative along tangent
///   coordinate c of q, i.e. along `kane.retract(model, q, dq)` with
///   ``dq = h e_c`` (one tangent coordinate per speed: a revolute or
///   prismatic joint's angle or displacement; a free joint's translation
///   δp in parent joint-frame components, then its rotation vector δθ in
///   the body frame, ``Q ← Q ⊗ exp(δθ/2)``; a spherical joint's body-frame
///   rotation vector; a planar joint's motion at constant speeds for unit
///   time);
/// - ``dtau_du`` (nu x nu): ∂τ/∂u;
/// - ``dtau_dudot`` (nu x nu): ∂τ/∂(du/dt) = M, the mass matrix;
/// - ``dtau_dt`` (nu) or None: ∂τ/∂t at fixed (q, u, udot), from the
///   prescribed motions (their rates, accelerations and jerks) and the
///   force elements' time dependence; None when a prescribed motion gives
///   no jerk (a callable returning three values) or an element's time
///   dependence is unknown, ``dt_unavailable`` (str or None) then says
///   which.
///
/// A free joint's speeds (and τ's entries) are the world-component
/// velocity (force), then the body-component angular velocity (torque).
/// Pinocchio's ``computeRNEADerivatives``
/// (whose free-flyer translation tangent is in the body frame: δp = R δp_Pin).
/// O(n) per column.
///
/// Raises ValueError for a wrong length or a non-finite t, kane.EvalError
/// for a state the dynamics refuses and for a force element without exact
/// derivatives (a Python force callable, drag, contact, central gravity:
/// the library's DerivativesUnavailable, never a finite-difference
/// fallback).
#[pyfunction]
#[pyo3(signature = (model, q, u, udot, t = 0.0))]
pub fn inverse_dynamics_derivatives<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    udot: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyDict>> {
    check_time(t, "t")?;
    let m = &model.model;
    let (nq, nu) = (m.nq(), m.nu());
    with_vec(q, "q", nq, |q| {
        with_vec(u, "u", nu, |u| {
            with_vec(udot, "udot", nu, |udot| {
                let (mut ws, mut d) = buffers(m)?;
                m.inverse_dynamics_derivatives(&mut ws, &mut d, t, q, u, udot)
                    .map_err(py_err)?;
                let out = PyDict::new(py);
                out.set_item("tau", PyArray1::from_slice(py, d.tau()))?;
                out.set_item("dtau_dq", to_numpy(py, d.tau_wrt_q())?)?;
                out.set_item("dtau_du", to_numpy(py, d.tau_wrt_u())?)?;
                out.set_item("dtau_dudot", to_numpy(py, d.tau_wrt_udot())?)?;
                time_items(py, &out, &d, false)?;
                Ok(out)
            })
        })
    })
}

/// The forward dynamics du/dt at (t, q, u) with joint forces `tau` (as
/// `Model.udot`) and its exact derivatives, as a dict of numpy arrays:
///
/// - ``udot`` (nu): du/dt (to round-off, `Model.udot`'s);
/// - ``dudot_dq`` (nu x nu): ∂(du/dt)/∂δq = −M⁻¹ ∂τ/∂δq, along the tangent
///   of `kane.retract` (see `inverse_dynamics_derivatives`);
/// - ``dudot_du`` (nu x nu): ∂(du/dt)/∂u = −M⁻¹ ∂τ/∂u;
/// - ``dudot_dtau`` (nu x nu): ∂(du/dt)/∂tau = M⁻¹;
/// - ``dtau_dq``, ``dtau_du``, ``dtau_dudot`` (nu x nu): the inverse
///   dynamics' derivatives at this du/dt (``dtau_dudot`` = M).
///
/// - ``dudot_dt`` (nu) or None: ∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t at fixed (q, u,
///   tau), and ``dtau_dt``, ``dt_unavailable`` as in
///   `inverse_dynamics_derivatives`.
///
/// Pinocchio's ``computeABADerivatives``.
/// Raises as `inverse_dynamics_derivatives` does, and ValueError for a
/// `tau` of wrong length or with non-finite entries.
#[pyfunction]
#[pyo3(signature = (model, q, u, t = 0.0, tau = None))]
pub fn udot_derivatives<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    t: f64,
    tau: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    check_time(t, "t")?;
    let m = &model.model;
    let (nq, nu) = (m.nq(), m.nu());
    with_vec(q, "q", nq, |q| {
        with_vec(u, "u", nu, |u| {
            with_tau(tau, nu, |tau| {
                let (mut ws, mut d) = buffers(m)?;
                {
                    let _tau = TauGuard::new(tau);
                    m.udot_derivatives(&mut ws, &mut d, t, q, u)
                        .map_err(py_err)?;
                }
                let out = PyDict::new(py);
                out.set_item("udot", PyArray1::from_slice(py, d.udot()))?;
                out.set_item("dudot_dq", to_numpy(py, d.udot_wrt_q())?)?;
                out.set_item("dudot_du", to_numpy(py, d.udot_wrt_u())?)?;
                out.set_item("dudot_dtau", to_numpy(py, d.udot_wrt_tau())?)?;
                out.set_item("dtau_dq", to_numpy(py, d.tau_wrt_q())?)?;
                out.set_item("dtau_du", to_numpy(py, d.tau_wrt_u())?)?;
                out.set_item("dtau_dudot", to_numpy(py, d.tau_wrt_udot())?)?;
                time_items(py, &out, &d, true)?;
                Ok(out)
            })
        })
    })
}

/// `dtau_dt` (and `dudot_dt` with `forward`) as arrays, or None with the
/// reason in `dt_unavailable`.
fn time_items(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    d: &DynamicsDerivatives,
    forward: bool,
) -> PyResult<()> {
    // The du/dt column exists after the forward dynamics' call only.
    let udot = if forward {
        d.udot_wrt_t().map(Some)
    } else {
        Ok(None)
    };
    match (d.tau_wrt_t(), udot) {
        (Ok(tau), Ok(udot)) => {
            out.set_item("dtau_dt", PyArray1::from_slice(py, tau))?;
            if let Some(udot) = udot {
                out.set_item("dudot_dt", PyArray1::from_slice(py, udot))?;
            }
            out.set_item("dt_unavailable", py.None())
        }
        (Err(e), _) | (_, Err(e)) => {
            out.set_item("dtau_dt", py.None())?;
            if forward {
                out.set_item("dudot_dt", py.None())?;
            }
            out.set_item("dt_unavailable", e.to_string())
        }
    }
}

/// q ⊕ dq: a new q (length nq), `q` moved along the tangent `dq` (length
/// nu, one entry per speed): the motion at the constant speeds `dq` for
/// unit time, joint by joint (a revolute angle or prismatic displacement
/// adds; a free joint's translation adds, in parent joint-frame
/// components, and its quaternion turns by the body-frame rotation vector,
/// ``Q ← Q ⊗ exp(δθ/2)``). The chart of the derivatives with respect to q.
/// Raises ValueError for wrong lengths, kane.EvalError for non-finite
/// entries.
#[pyfunction]
pub fn retract<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    dq: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = &model.model;
    let (nq, nu) = (m.nq(), m.nu());
    with_vec(q, "q", nq, |q| {
        with_vec(dq, "dq", nu, |dq| {
            new_vec(py, nq, |out| {
                out.copy_from_slice(q);
                m.retract(out, dq).map_err(py_err)
            })
        })
    })
}

/// Registers the three functions on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_dynamics_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(udot_derivatives, m)?)?;
    m.add_function(wrap_pyfunction!(retract, m)?)?;
    Ok(())
}
