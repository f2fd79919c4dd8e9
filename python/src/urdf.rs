//! `kane.load_urdf`, `kane.load_urdf_string`: robots from URDF files.

use kane::UniformGravity;
use kane::contact::{CompliantContact, ContactGeometry, JointLimit, LimitEnforcement};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use pyo3::prelude::*;

use crate::arrays;
use crate::callbacks::JointTorques;
use crate::contact;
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

/// The contact options of a URDF model: the compliant contact's laws
/// (kane.CompliantContact) with the ground plane's height (None: no
/// ground), and the joint limits' enforcement (kane.SpringDamperLimit or
/// kane.ImpactLimit), each as the Python object given (for pickling).
#[derive(Default)]
pub struct Extras {
    /// `contact=`.
    pub contact: Option<Py<PyAny>>,
    /// `ground_height=`.
    pub ground_height: Option<f64>,
    /// `joint_limits=`.
    pub joint_limits: Option<Py<PyAny>>,
}

impl Extras {
    /// A copy (the Python objects shared).
    pub fn clone_ref(&self, py: Python<'_>) -> Extras {
        Extras {
            contact: self.contact.as_ref().map(|c| c.clone_ref(py)),
            ground_height: self.ground_height,
            joint_limits: self.joint_limits.as_ref().map(|c| c.clone_ref(py)),
        }
    }
}

/// Builds the model of URDF `text`: the robot (with its spring-damper
/// joint limits), then uniform gravity, then the compliant contact of the
/// ground plane and the `<collision>` shapes, then the joint forces of the
/// calls (`tau`).
pub fn build(
    text: String,
    base: &str,
    gravity: &Bound<'_, PyAny>,
    joint_dynamics: &str,
    mimic: &str,
    extras: Extras,
) -> PyResult<PyModel> {
    let opts = options(base, joint_dynamics, mimic)?;
    let py = gravity.py();
    let law = match &extras.contact {
        Some(c) => Some(contact::law(c.bind(py), "contact")?),
        None => None,
    };
    let enforcement = match &extras.joint_limits {
        Some(l) => Some(contact::enforcement(l.bind(py), "joint_limits")?),
        None => None,
    };
    if let Some(h) = extras.ground_height
        && !h.is_finite()
    {
        return Err(value_error(format!("`ground_height` = {h} must be finite")));
    }
    let g = arrays::vec3(gravity, "gravity")?;
    if !g.iter().all(|x| x.is_finite()) {
        return Err(value_error(format!("`gravity` = {g:?} must be finite")));
    }
    let ground = extras.ground_height;
    type Built = (kane::Model, Option<CompliantContact>, Vec<JointLimit>);
    let (model, element, impact_limits) = py
        .detach(|| -> Result<Built, kane::Error> {
            let mut robot = urdf::load_str(&text, &opts)?;
            let mut impact_limits = Vec::new();
            if let Some(e) = enforcement {
                robot.enforce_joint_limits(e)?;
                impact_limits = robot.joint_limits()?;
                impact_limits
                    .retain(|l| matches!(l.enforcement(), LimitEnforcement::Impact { .. }));
            }
            let mut element = None;
            let mut geometries = Vec::new();
            if law.is_some() {
                // The geometries name the bodies of the model built from
                // this robot; a probe build gives them (same ids).
                let probe = robot.clone().build()?;
                if let Some(h) = ground {
                    geometries.push(ContactGeometry::ground_plane("ground", h)?);
                }
                geometries.extend(robot.contact_geometries(&probe)?);
            }
            let mut b = robot.into_builder()?;
            b.add_force(UniformGravity { acceleration: g });
            if let Some(law) = law {
                let c = CompliantContact::with_options(
                    geometries,
                    law.normal,
                    law.friction,
                    law.options,
                )?;
                b.add_force(c.clone());
                element = Some(c);
            }
            b.add_force(JointTorques);
            Ok((b.build()?, element, impact_limits))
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
            extras,
        },
    )
    .with_contact(element, impact_limits))
}

/// Loads a robot from a URDF file: `base` "fixed" (the root link is the
/// ground) or "floating" (a free joint named "root_joint": q starts with the
/// root position and its quaternion (w, x, y, z), u with the root origin's
/// velocity in world components and the angular velocity in root-link
/// components); uniform `gravity` (m/s², world components);
/// `joint_dynamics` "reject" | "ignore" | "damping" for non-zero
/// `<dynamics damping friction>`; `mimic` "reject" | "independent".
/// `contact` (a kane.CompliantContact): compliant contact among the
/// ground plane z = `ground_height` (m; None: no ground), named "ground",
/// and the links' `<collision>` spheres and boxes (named `link/i`; meshes,
/// cylinders and capsules are skipped). `joint_limits` (a
/// kane.SpringDamperLimit or kane.ImpactLimit): enforce the `<limit lower
/// upper>` of the revolute and prismatic joints (off by default).
/// Errors: `kane.UrdfError` (the element at fault named),
/// `kane.BuildError`, `kane.ImpactError`, `ValueError` for an unknown
/// option.
#[pyfunction]
#[pyo3(signature = (path, base = "fixed", gravity = None, joint_dynamics = "reject", mimic = "reject",
    contact = None, ground_height = Some(0.0), joint_limits = None),
    text_signature = "(path, base='fixed', gravity=None, joint_dynamics='reject', mimic='reject', \
    contact=None, ground_height=0.0, joint_limits=None)")]
#[allow(clippy::too_many_arguments)]
pub fn load_urdf(
    py: Python<'_>,
    path: std::path::PathBuf,
    base: &str,
    gravity: Option<&Bound<'_, PyAny>>,
    joint_dynamics: &str,
    mimic: &str,
    contact: Option<Py<PyAny>>,
    ground_height: Option<f64>,
    joint_limits: Option<Py<PyAny>>,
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
    load_urdf_string(
        py,
        text,
        base,
        gravity,
        joint_dynamics,
        mimic,
        contact,
        ground_height,
        joint_limits,
    )
}

/// Loads a robot from URDF text (see `load_urdf`).
#[pyfunction]
#[pyo3(signature = (text, base = "fixed", gravity = None, joint_dynamics = "reject", mimic = "reject",
    contact = None, ground_height = Some(0.0), joint_limits = None),
    text_signature = "(text, base='fixed', gravity=None, joint_dynamics='reject', mimic='reject', \
    contact=None, ground_height=0.0, joint_limits=None)")]
#[allow(clippy::too_many_arguments)]
pub fn load_urdf_string(
    py: Python<'_>,
    text: String,
    base: &str,
    gravity: Option<&Bound<'_, PyAny>>,
    joint_dynamics: &str,
    mimic: &str,
    contact: Option<Py<PyAny>>,
    ground_height: Option<f64>,
    joint_limits: Option<Py<PyAny>>,
) -> PyResult<PyModel> {
    let default = (0.0, 0.0, -9.81).into_pyobject(py)?.into_any();
    let g = gravity.unwrap_or(&default);
    let none = |o: Option<Py<PyAny>>| o.filter(|o| !o.is_none(py));
    let extras = Extras {
        contact: none(contact),
        ground_height,
        joint_limits: none(joint_limits),
    };
    build(text, base, g, joint_dynamics, mimic, extras)
}
