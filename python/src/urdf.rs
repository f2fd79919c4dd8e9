//! `kane.load_urdf`, `kane.load_urdf_string`: robots from URDF files.

use kane::UniformGravity;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use pyo3::prelude::*;

use crate::arrays;
use crate::callbacks::JointTorques;
use crate::errors::{py_err, value_error};
use crate::model::PyModel;
use crate::pickle::Description;

fn options(base: &str, joint_dynamics: &str, mimic: &str) -> PyResult<UrdfOptions> {
    let base = match base {
        "fixed" => Base::Fixed,
        "floating" => Base::Floating,
        other => {
            return Err(value_error(format!(
                "`base` = {other:?}: expected \"fixed\" or \"floating\""
            )));
        }
    };
    let jd = match joint_dynamics {
        "reject" => JointDynamics::Reject,
        "ignore" => JointDynamics::Ignore,
        "damping" => JointDynamics::ViscousDamping,
        other => {
            return Err(value_error(format!(
                "`joint_dynamics` = {other:?}: expected \"reject\", \"ignore\" or \"damping\""
            )));
        }
    };
    let mimic = match mimic {
        "reject" => MimicJoints::Reject,
        "independent" => MimicJoints::Independent,
        other => {
            return Err(value_error(format!(
                "`mimic` = {other:?}: expected \"reject\" or \"independent\""
            )));
        }
    };
    Ok(UrdfOptions::default()
        .with_base(base)
        .with_joint_dynamics(jd)
        .with_mimic(mimic))
}

/// Builds the model of URDF `text`: the robot, then uniform gravity, then
/// the joint forces of the calls (`tau`).
pub fn build(
    text: String,
    base: &str,
    gravity: &Bound<'_, PyAny>,
    joint_dynamics: &str,
    mimic: &str,
) -> PyResult<PyModel> {
    let opts = options(base, joint_dynamics, mimic)?;
    let g = arrays::vec3(gravity, "gravity")?;
    if !g.iter().all(|x| x.is_finite()) {
        return Err(value_error(format!("`gravity` = {g:?} must be finite")));
    }
    let py = gravity.py();
    let model = py
        .detach(|| -> Result<kane::Model, kane::Error> {
            let robot = urdf::load_str(&text, &opts)?;
            let mut b = robot.into_builder()?;
            b.add_force(UniformGravity { acceleration: g });
            b.add_force(JointTorques);
            Ok(b.build()?)
        })
        .map_err(py_err)?;
    Ok(PyModel::new(
        model,
        Description::Urdf {
            text,
            base: base.to_string(),
            gravity: [g.x, g.y, g.z],
            joint_dynamics: joint_dynamics.to_string(),
            mimic: mimic.to_string(),
        },
    ))
}

/// Loads a robot from a URDF file: `base` "fixed" (the root link is the
/// ground) or "floating" (a free joint named "root_joint": q starts with the
/// root position and its quaternion (w, x, y, z), u with the root origin's
/// velocity in world components and the angular velocity in root-link
/// components); uniform `gravity` (m/s², world components);
/// `joint_dynamics` "reject" | "ignore" | "damping" for non-zero
/// `<dynamics damping friction>`; `mimic` "reject" | "independent".
/// Errors: `kane.UrdfError` (the element at fault named),
/// `kane.BuildError`, `ValueError` for an unknown option.
#[pyfunction]
#[pyo3(signature = (path, base = "fixed", gravity = None, joint_dynamics = "reject", mimic = "reject"))]
pub fn load_urdf(
    py: Python<'_>,
    path: std::path::PathBuf,
    base: &str,
    gravity: Option<&Bound<'_, PyAny>>,
    joint_dynamics: &str,
    mimic: &str,
) -> PyResult<PyModel> {
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(_) => {
            // The library's own error for the file (path and reason).
            return Err(py_err(
                urdf::load_file(&path, &UrdfOptions::default())
                    .err()
                    .unwrap_or(kane::Error::Urdf(urdf::UrdfError::Io {
                        path: path.display().to_string(),
                        message: "cannot be read".into(),
                    })),
            ));
        }
    };
    load_urdf_string(py, text, base, gravity, joint_dynamics, mimic)
}

/// Loads a robot from URDF text (see `load_urdf`).
#[pyfunction]
#[pyo3(signature = (text, base = "fixed", gravity = None, joint_dynamics = "reject", mimic = "reject"))]
pub fn load_urdf_string(
    py: Python<'_>,
    text: String,
    base: &str,
    gravity: Option<&Bound<'_, PyAny>>,
    joint_dynamics: &str,
    mimic: &str,
) -> PyResult<PyModel> {
    let default = (0.0, 0.0, -9.81).into_pyobject(py)?.into_any();
    let g = gravity.unwrap_or(&default);
    build(text, base, g, joint_dynamics, mimic)
}
