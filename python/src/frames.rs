//! Frames, Jacobians and centroidal quantities as module-level functions:
//! `kane.frame_jacobian(model, q, frame)`, `kane.centroidal_momentum_matrix`,
//! ... (the library's `Kinematics::frame_*` and
//! `Model::centroidal_momentum_matrix` / `center_of_mass_jacobian`).
//!
//! Conventions (as the library's): 6-vectors and Jacobian rows are linear
//! first (velocity of the frame origin), then angular; `components` is
//! `"world"` (Pinocchio's LOCAL_WORLD_ALIGNED) or `"local"` (the frame's
//! axes, Pinocchio's LOCAL). A frame is named: a model frame (every URDF
//! link, fixed-jointed links included) or, failing that, a body (its body
//! frame). Inputs are checked here (shapes by `arrays`, finiteness by the
//! library); every refusal is a `ValueError` or a `kane.EvalError`.

use kane::kinematics::{Components, FrameRef};
use kane::{Model, Workspace};
use nalgebra::DMatrix;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{new_matrix, with_vec};
use crate::errors::{py_err, value_error};
use crate::model::{PyModel, check_time};

/// Registers the functions of this file on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(frame_names, m)?)?;
    m.add_function(wrap_pyfunction!(frame_pose, m)?)?;
    m.add_function(wrap_pyfunction!(frame_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(frame_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(frame_bias_acceleration, m)?)?;
    m.add_function(wrap_pyfunction!(center_of_mass, m)?)?;
    m.add_function(wrap_pyfunction!(com_jacobian, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_momentum_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(centroidal_momentum, m)?)?;
    Ok(())
}

fn components(name: &str) -> PyResult<Components> {
    match name {
        "world" => Ok(Components::World),
        "local" => Ok(Components::Local),
        other => Err(value_error(format!(
            "`components` must be \"world\" or \"local\", got {other:?}"
        ))),
    }
}

fn frame_ref(model: &Model, name: &str) -> PyResult<FrameRef> {
    if let Some(f) = model.frame_id(name) {
        return Ok(f.into());
    }
    if let Some(b) = model.body_id(name) {
        return Ok(b.into());
    }
    Err(value_error(format!(
        "no frame or body named `{name}` (the model has {} frames and {} bodies; see kane.frame_names)",
        model.frames().len(),
        model.num_bodies()
    )))
}

/// Runs `f` on a kinematics view at `(t, q, u)` (`u` zero when `None`).
fn with_kinematics<R>(
    model: &Model,
    q: &Bound<'_, PyAny>,
    u: Option<&Bound<'_, PyAny>>,
    t: f64,
    f: impl FnOnce(&kane::Kinematics<'_>) -> PyResult<R>,
) -> PyResult<R> {
    check_time(t, "t")?;
    let (nq, nu) = (model.nq(), model.nu());
    let mut ws = Workspace::try_new(model).map_err(py_err)?;
    with_vec(q, "q", nq, |q| {
        let run = |ws: &mut Workspace, u: &[f64]| {
            let kin = model.kinematics(ws, t, q, u).map_err(py_err)?;
            f(&kin)
        };
        match u {
            Some(u) => with_vec(u, "u", nu, |u| run(&mut ws, u)),
            None => run(&mut ws, &vec![0.0; nu]),
        }
    })
}

fn to_rows(m: &DMatrix<f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    for i in 0..m.nrows() {
        out.extend(m.row(i).iter());
    }
    out
}

fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// The names of the model's frames (one per URDF link), in order.
#[pyfunction]
fn frame_names(model: &Bound<'_, PyModel>) -> Vec<String> {
    let m = &model.get().model;
    m.frames().iter().map(|f| f.name().to_string()).collect()
}

/// A pose as numpy arrays: origin (3,) and rotation (3, 3).
type Pose<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// The pose of `frame` at (t, q): its origin (3,), m, and its rotation
/// matrix (3, 3) mapping frame components to world components.
#[pyfunction]
#[pyo3(signature = (model, q, frame, t = 0.0))]
fn frame_pose<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: &str,
    t: f64,
) -> PyResult<Pose<'py>> {
    let m = &model.get().model;
    let target = frame_ref(m, frame)?;
    let pose = with_kinematics(m, q, None, t, |kin| kin.frame_pose(target).map_err(py_err))?;
    let r = pose.rotation.to_rotation_matrix();
    let rows: Vec<f64> = (0..9).map(|i| r[(i / 3, i % 3)]).collect();
    Ok((
        array1(py, pose.translation.vector.as_slice()),
        new_matrix(py, 3, 3, rows)?,
    ))
}

/// The (6, nu) Jacobian of `frame` at (t, q): rows 0-2 the velocity of the
/// frame origin, rows 3-5 its angular velocity, per unit speed, in
/// `components` ("world" or "local").
#[pyfunction]
#[pyo3(signature = (model, q, frame, components = "world", t = 0.0))]
fn frame_jacobian<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    frame: &str,
    components: &str,
    t: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = &model.get().model;
    let (target, c) = (frame_ref(m, frame)?, self::components(components)?);
    let mut j = DMatrix::zeros(6, m.nu());
    with_kinematics(m, q, None, t, |kin| {
        kin.frame_jacobian(target, c, &mut j).map_err(py_err)
    })?;
    new_matrix(py, 6, m.nu(), to_rows(&j))
}

/// The velocity of the frame origin and the frame's angular velocity (6,)
/// at (t, q, u): `J u` plus the prescribed joints' part.
#[pyfunction]
#[pyo3(signature = (model, q, u, frame, components = "world", t = 0.0))]
fn frame_velocity<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    frame: &str,
    components: &str,
    t: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = &model.get().model;
    let (target, c) = (frame_ref(m, frame)?, self::components(components)?);
    let v = with_kinematics(m, q, Some(u), t, |kin| {
        kin.frame_velocity(target, c).map_err(py_err)
    })?;
    Ok(array1(py, v.as_slice()))
}

/// The bias acceleration (6,) of the frame at (t, q, u): the classical
/// acceleration of its origin and its angular acceleration at du/dt = 0
/// (`dJ/dt u` plus the prescribed joints' part).
#[pyfunction]
#[pyo3(signature = (model, q, u, frame, components = "world", t = 0.0))]
fn frame_bias_acceleration<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    frame: &str,
    components: &str,
    t: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = &model.get().model;
    let (target, c) = (frame_ref(m, frame)?, self::components(components)?);
    let b = with_kinematics(m, q, Some(u), t, |kin| {
        kin.frame_bias_acceleration(target, c).map_err(py_err)
    })?;
    Ok(array1(py, b.as_slice()))
}

/// Runs `f` with a workspace on checked (t, q, u) slices (`u` zero when
/// `None`).
fn with_state<R>(
    model: &Model,
    q: &Bound<'_, PyAny>,
    u: Option<&Bound<'_, PyAny>>,
    t: f64,
    f: impl FnOnce(&mut Workspace, &[f64], &[f64]) -> PyResult<R>,
) -> PyResult<R> {
    check_time(t, "t")?;
    let (nq, nu) = (model.nq(), model.nu());
    let mut ws = Workspace::try_new(model).map_err(py_err)?;
    with_vec(q, "q", nq, |q| match u {
        Some(u) => with_vec(u, "u", nu, |u| f(&mut ws, q, u)),
        None => f(&mut ws, q, &vec![0.0; nu]),
    })
}

/// The system's centre of mass (3,) at (t, q), m, world components.
#[pyfunction]
#[pyo3(signature = (model, q, t = 0.0))]
fn center_of_mass<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let m = &model.get().model;
    let c = with_kinematics(m, q, None, t, |kin| Ok(kin.system_center_of_mass()))?;
    Ok(array1(py, c.as_slice()))
}

/// The (3, nu) Jacobian of the centre of mass at (t, q), world components:
/// its velocity is `J u` plus the prescribed joints' part.
#[pyfunction]
#[pyo3(signature = (model, q, t = 0.0))]
fn com_jacobian<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = &model.get().model;
    let mut j = DMatrix::zeros(3, m.nu());
    with_state(m, q, None, t, |ws, q, u| {
        m.center_of_mass_jacobian(ws, t, q, u, &mut j)
            .map_err(py_err)
    })?;
    new_matrix(py, 3, m.nu(), to_rows(&j))
}

/// The (6, nu) centroidal momentum matrix A_G at (t, q): rows 0-2 linear
/// momentum, rows 3-5 angular momentum about the centre of mass, per unit
/// speed, world components (Pinocchio's `ccrba`).
#[pyfunction]
#[pyo3(signature = (model, q, t = 0.0))]
fn centroidal_momentum_matrix<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = &model.get().model;
    let mut a = DMatrix::zeros(6, m.nu());
    with_state(m, q, None, t, |ws, q, u| {
        m.centroidal_momentum_matrix(ws, t, q, u, &mut a)
            .map_err(py_err)
    })?;
    new_matrix(py, 6, m.nu(), to_rows(&a))
}

/// The centroidal momentum at (t, q, u) as a dict: `momentum` h_G (6,) =
/// A_G u + `prescribed_momentum`, `bias` (6,) its rate at du/dt = 0
/// (Pinocchio's `dAg v` on a fixed base), `center_of_mass` (3,), `mass`.
#[pyfunction]
#[pyo3(signature = (model, q, u, t = 0.0))]
fn centroidal_momentum<'py>(
    py: Python<'py>,
    model: &Bound<'py, PyModel>,
    q: &Bound<'py, PyAny>,
    u: &Bound<'py, PyAny>,
    t: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &model.get().model;
    let mut a = DMatrix::zeros(6, m.nu());
    let h = with_state(m, q, Some(u), t, |ws, q, u| {
        m.centroidal_momentum_matrix(ws, t, q, u, &mut a)
            .map_err(py_err)
    })?;
    let d = PyDict::new(py);
    d.set_item("momentum", array1(py, h.momentum.as_slice()))?;
    d.set_item(
        "prescribed_momentum",
        array1(py, h.prescribed_momentum.as_slice()),
    )?;
    d.set_item("bias", array1(py, h.momentum_rate_bias.as_slice()))?;
    d.set_item("center_of_mass", array1(py, h.center_of_mass.as_slice()))?;
    d.set_item("mass", h.mass)?;
    Ok(d)
}
