//! Pickling by description: a model is rebuilt from what made it (the URDF
//! text and options, the builder's calls, a built-in model's parameters), so
//! that process pools and cluster schedulers can ship it. A model holding a
//! Python callable has no such description and refuses to pickle.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::errors::value_error;

/// What a model was built from.
pub enum Description {
    /// `load_urdf` / `load_urdf_string`: the text and the options.
    Urdf {
        /// The URDF text.
        text: String,
        /// `"fixed"` or `"floating"`.
        base: String,
        /// Uniform gravity, m/s².
        gravity: [f64; 3],
        /// `"reject"`, `"ignore"` or `"damping"`.
        joint_dynamics: String,
        /// `"reject"` or `"independent"`.
        mimic: String,
        /// Contact and joint-limit options.
        extras: crate::urdf::Extras,
    },
    /// `ModelBuilder`: its calls, each `(method, args, kwargs)`.
    Builder {
        /// The recorded calls.
        calls: Py<PyList>,
    },
    /// `kane.models.space_robot(...)`: its six parameters.
    SpaceRobot {
        /// `(satellite_mass, length, yellow_amplitude, yellow_frequency,
        /// green_amplitude, green_frequency)`.
        params: [f64; 6],
    },
    /// Not picklable, and why.
    Unpicklable(String),
}

impl Description {
    /// `(kane._kane._rebuild, (kind, payload))` for `__reduce__`.
    pub fn reduce<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = py.import("kane._kane")?.getattr("_rebuild")?;
        let args = match self {
            Description::Urdf {
                text,
                base,
                gravity,
                joint_dynamics,
                mimic,
                extras,
            } => {
                let e = extras.clone_ref(py);
                let payload = (
                    text.as_str(),
                    base.as_str(),
                    gravity.to_vec(),
                    joint_dynamics.as_str(),
                    mimic.as_str(),
                    (e.contact, e.ground_height, e.joint_limits),
                )
                    .into_pyobject(py)?;
                PyTuple::new(
                    py,
                    ["urdf".into_pyobject(py)?.into_any(), payload.into_any()],
                )?
            }
            Description::Builder { calls } => {
                // A copy, so that the pickle does not share the model's list.
                let calls = PyList::new(py, calls.bind(py).iter())?;
                PyTuple::new(
                    py,
                    ["builder".into_pyobject(py)?.into_any(), calls.into_any()],
                )?
            }
            Description::SpaceRobot { params } => PyTuple::new(
                py,
                [
                    "space_robot".into_pyobject(py)?.into_any(),
                    params.to_vec().into_pyobject(py)?.into_any(),
                ],
            )?,
            Description::Unpicklable(why) => {
                return Err(PyTypeError::new_err(format!(
                    "cannot pickle this kane.Model: {why}; a model is pickled by its description, \
                     and a Python callable is not one (use the library's force elements and \
                     motions, or rebuild the model in each process)"
                )));
            }
        };
        Ok((rebuild, args))
    }

    /// A short text for `repr`.
    pub fn summary(&self) -> String {
        match self {
            Description::Urdf { base, .. } => format!("from URDF, {base} base"),
            Description::Builder { calls } => Python::attach(|py| {
                format!("built by ModelBuilder, {} calls", calls.bind(py).len())
            }),
            Description::SpaceRobot { .. } => "the space robot".to_string(),
            Description::Unpicklable(why) => format!("not picklable: {why}"),
        }
    }
}

/// Rebuilds a model from a pickled description (internal).
#[pyfunction]
pub fn _rebuild(py: Python<'_>, kind: &str, payload: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let model = match kind {
        "urdf" => {
            type Extras = (Option<Py<PyAny>>, Option<f64>, Option<Py<PyAny>>);
            type Payload = (String, String, Vec<f64>, String, String, Extras);
            let (text, base, gravity, jd, mimic, (contact, ground_height, joint_limits)): Payload =
                payload.extract()?;
            let g = gravity.into_pyobject(py)?;
            let extras = crate::urdf::Extras {
                contact,
                ground_height,
                joint_limits,
            };
            crate::urdf::build(text, &base, &g, &jd, &mimic, extras)?
        }
        "builder" => {
            let b = py.import("kane._kane")?.getattr("ModelBuilder")?.call0()?;
            for call in payload.cast::<PyList>()?.iter() {
                let (name, args, kwargs): (String, Bound<'_, PyTuple>, Bound<'_, PyDict>) =
                    call.extract()?;
                b.getattr(name.as_str())?.call(args, Some(&kwargs))?;
            }
            return Ok(b.call_method0("build")?.unbind());
        }
        "space_robot" => {
            let p: Vec<f64> = payload.extract()?;
            if p.len() != 6 {
                return Err(value_error(
                    "space robot description: six parameters expected",
                ));
            }
            crate::space_robot::build_model([p[0], p[1], p[2], p[3], p[4], p[5]])?
        }
        other => return Err(value_error(format!("unknown model description `{other}`"))),
    };
    Ok(Py::new(py, model)?.into_any())
}
