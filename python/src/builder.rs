//! `kane.ModelBuilder`: bodies, joints, prescribed motions and force
//! elements of the library's types (and Python callables), recorded so that
//! the built model pickles by its description.

use std::sync::Arc;

use kane::motion::{Constant, OneMinusCos, Polynomial, PrescribedMotion, Sinusoid};
use kane::{
    Body, BodyId, BodyLoad, ForwardDynamics, Joint, ModelBuilder, Parent, SpringDamper,
    UniformGravity,
};
use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use kane::contact::{CompliantContact, ContactGeometry, JointLimit, install_joint_limits};

use crate::arrays;
use crate::callbacks::{JointTorques, PyForce, PyMotion};
use crate::contact;
use crate::errors::{BuildError, py_err, value_error};
use crate::model::PyModel;
use crate::motions::{PyConstant, PyOneMinusCos, PyPolynomial, PySinusoid};
use crate::pickle::Description;

struct State {
    builder: ModelBuilder,
    /// Contact geometries added so far, and the element once added.
    geometries: Vec<ContactGeometry>,
    contact: Option<CompliantContact>,
    impact_limits: Vec<JointLimit>,
    ids: Vec<BodyId>,
    names: Vec<String>,
    /// Each body's joint name (for the limits' messages).
    joint_names: Vec<String>,
    calls: Py<PyList>,
    callback: Option<String>,
    forward_dynamics: Option<ForwardDynamics>,
}

/// Builds a model body by body: `add_body` for each body with its joint
/// (and, for a 1-DOF joint, an optional prescribed motion), the `add_*`
/// force elements, then `build()`. Body indices (ints) or names refer to
/// bodies added before. A builder builds once.
#[pyclass(module = "kane._kane", name = "ModelBuilder")]
pub struct PyModelBuilder {
    state: Option<State>,
}

fn closed() -> PyErr {
    BuildError::new_err("this ModelBuilder has already built its model; make a new one")
}

fn placement(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Isometry3<f64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Isometry3::identity());
    };
    let (p, q): (Bound<'_, PyAny>, Bound<'_, PyAny>) = obj.extract().map_err(|_| {
        value_error(format!(
            "`{name}` must be (position, quaternion): a 3-vector and (w, x, y, z)"
        ))
    })?;
    let p = arrays::vec3(&p, name)?;
    let q = arrays::vec(&q, name, 4)?;
    if !p.iter().chain(q.iter()).all(|x| x.is_finite()) {
        return Err(value_error(format!("`{name}` must be finite")));
    }
    let quat = Quaternion::new(q[0], q[1], q[2], q[3]);
    let n = quat.norm();
    if (n - 1.0).abs() > 1e-9 {
        return Err(value_error(format!(
            "`{name}`: the quaternion (w, x, y, z) must be unit to 1e-9, its norm is {n}"
        )));
    }
    Ok(Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_quaternion(quat),
    ))
}

fn motion(obj: &Bound<'_, PyAny>) -> PyResult<(Arc<dyn PrescribedMotion>, bool)> {
    if let Ok(m) = obj.cast::<PySinusoid>() {
        let m = m.get();
        return Ok((
            Arc::new(Sinusoid {
                amplitude: m.amplitude,
                angular_frequency: m.angular_frequency,
                phase: m.phase,
                offset: m.offset,
            }),
            false,
        ));
    }
    if let Ok(m) = obj.cast::<PyOneMinusCos>() {
        let m = m.get();
        return Ok((
            Arc::new(OneMinusCos {
                amplitude: m.amplitude,
                angular_frequency: m.angular_frequency,
            }),
            false,
        ));
    }
    if let Ok(m) = obj.cast::<PyConstant>() {
        return Ok((Arc::new(Constant(m.get().value)), false));
    }
    if let Ok(m) = obj.cast::<PyPolynomial>() {
        return Ok((
            Arc::new(Polynomial {
                coefficients: m.get().coefficients.clone(),
            }),
            false,
        ));
    }
    if obj.is_callable() {
        return Ok((
            Arc::new(PyMotion {
                f: obj.clone().unbind(),
            }),
            true,
        ));
    }
    Err(value_error(
        "`motion` must be kane.Sinusoid, kane.OneMinusCos, kane.Constant, kane.Polynomial \
         or a callable t -> (q, dq/dt, d2q/dt2[, d3q/dt3])",
    ))
}

impl PyModelBuilder {
    fn state(&mut self) -> PyResult<&mut State> {
        self.state.as_mut().ok_or_else(closed)
    }

    fn body_ref(state: &State, obj: &Bound<'_, PyAny>, what: &str) -> PyResult<BodyId> {
        if let Ok(i) = obj.extract::<usize>() {
            return state.ids.get(i).copied().ok_or_else(|| {
                value_error(format!(
                    "`{what}` = {i}: no such body (the builder has {} bodies)",
                    state.ids.len()
                ))
            });
        }
        if let Ok(name) = obj.extract::<String>() {
            return match state.names.iter().position(|n| *n == name) {
                Some(i) => Ok(state.ids[i]),
                None => Err(value_error(format!(
                    "`{what}` = {name:?}: no body of that name; the bodies are {:?}",
                    state.names
                ))),
            };
        }
        Err(value_error(format!(
            "`{what}` must be a body index (int) or a body name (str)"
        )))
    }

    fn record(
        state: &State,
        py: Python<'_>,
        method: &str,
        args: Bound<'_, PyTuple>,
        kwargs: Bound<'_, PyDict>,
    ) -> PyResult<()> {
        let call = PyTuple::new(
            py,
            [
                method.into_pyobject(py)?.into_any(),
                args.into_any(),
                kwargs.into_any(),
            ],
        )?;
        state.calls.bind(py).append(call)
    }
}

#[pymethods]
impl PyModelBuilder {
    /// An empty builder.
    #[new]
    fn new(py: Python<'_>) -> Self {
        PyModelBuilder {
            state: Some(State {
                builder: ModelBuilder::new(),
                geometries: Vec::new(),
                contact: None,
                impact_limits: Vec::new(),
                ids: Vec::new(),
                names: Vec::new(),
                joint_names: Vec::new(),
                calls: PyList::empty(py).unbind(),
                callback: None,
                forward_dynamics: None,
            }),
        }
    }

    /// Adds body `name` of `mass` (kg) with its centre of mass
    /// `center_of_mass` (body frame, m) and `inertia` (3x3 about the centre
    /// of mass, body frame, kg m²; None: a point mass), on a joint to
    /// `parent` (None: the ground; a body index or name).
    ///
    /// `joint`: "revolute" or "prismatic" (about/along `axis`, joint-frame
    /// components), "free" (q: position, quaternion (w, x, y, z); u: the
    /// origin's velocity in world components, the angular velocity in body
    /// components), "spherical" (q: quaternion; u: angular velocity) or
    /// "fixed". `parent_placement` places the joint frame in the parent's
    /// frame, `child_placement` in the child's, each (position, quaternion
    /// (w, x, y, z)). `motion` prescribes a 1-DOF joint's coordinate
    /// (kane.Sinusoid, ..., or a callable t -> (q, dq/dt, d²q/dt²); a
    /// callable is slow and makes the model unpicklable). Returns the body's
    /// index.
    #[pyo3(signature = (name, mass, inertia = None, *, center_of_mass = None, parent = None,
        joint = "revolute", joint_name = None, axis = None, parent_placement = None,
        child_placement = None, motion = None))]
    #[allow(clippy::too_many_arguments)]
    fn add_body(
        &mut self,
        py: Python<'_>,
        name: String,
        mass: f64,
        inertia: Option<&Bound<'_, PyAny>>,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        parent: Option<&Bound<'_, PyAny>>,
        joint: &str,
        joint_name: Option<String>,
        axis: Option<&Bound<'_, PyAny>>,
        parent_placement: Option<&Bound<'_, PyAny>>,
        child_placement: Option<&Bound<'_, PyAny>>,
        motion: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let state = self.state()?;
        let inertia_m = match inertia.filter(|o| !o.is_none()) {
            None => Matrix3::zeros(),
            Some(i) => {
                let (_, v) = arrays::matrix(i, "inertia", Some(3), 3)?;
                Matrix3::from_row_slice(&v)
            }
        };
        let com = match center_of_mass.filter(|o| !o.is_none()) {
            None => Vector3::zeros(),
            Some(c) => arrays::vec3(c, "center_of_mass")?,
        };
        let parent_id = match parent.filter(|o| !o.is_none()) {
            None => Parent::Ground,
            Some(p) => Parent::Body(Self::body_ref(state, p, "parent")?),
        };
        let jname = joint_name
            .clone()
            .unwrap_or_else(|| format!("{name}_joint"));
        let axis_v = || -> PyResult<Vector3<f64>> {
            match axis.filter(|o| !o.is_none()) {
                Some(a) => arrays::vec3(a, "axis"),
                None => Err(value_error(format!("a {joint} joint needs an `axis`"))),
            }
        };
        let mut j = match joint {
            "revolute" => Joint::revolute(jname.clone(), axis_v()?),
            "prismatic" => Joint::prismatic(jname.clone(), axis_v()?),
            "free" => Joint::free(jname.clone()),
            "spherical" => Joint::spherical(jname.clone()),
            "fixed" => Joint::fixed(jname.clone()),
            other => {
                return Err(value_error(format!(
                    "`joint` = {other:?}: expected \"revolute\", \"prismatic\", \"free\", \
                     \"spherical\" or \"fixed\""
                )));
            }
        };
        j = j
            .with_parent_placement(placement(parent_placement, "parent_placement")?)
            .with_child_placement(placement(child_placement, "child_placement")?);
        let mut is_callback = false;
        if let Some(m) = motion.filter(|o| !o.is_none()) {
            let (m, cb) = self::motion(m)?;
            is_callback = cb;
            j = j.with_drive(kane::Drive::Prescribed(m));
        }
        let body = Body::new(name.clone(), mass, com, inertia_m).map_err(py_err)?;
        let id = state.builder.add_body(body, parent_id, j).map_err(py_err)?;
        state.ids.push(id);
        state.names.push(name.clone());
        state.joint_names.push(jname);
        if is_callback {
            state.callback = Some(format!("the motion of body `{name}` is a Python callable"));
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("inertia", inertia)?;
        kwargs.set_item("center_of_mass", center_of_mass)?;
        kwargs.set_item("parent", parent)?;
        kwargs.set_item("joint", joint)?;
        kwargs.set_item("joint_name", joint_name)?;
        kwargs.set_item("axis", axis)?;
        kwargs.set_item("parent_placement", parent_placement)?;
        kwargs.set_item("child_placement", child_placement)?;
        kwargs.set_item("motion", if is_callback { None } else { motion })?;
        let args = (name, mass).into_pyobject(py)?;
        Self::record(state, py, "add_body", args, kwargs)?;
        Ok(state.ids.len() - 1)
    }

    /// Adds uniform gravity `g` (m/s², world components) on every body.
    #[pyo3(signature = (g = None))]
    fn add_gravity(&mut self, py: Python<'_>, g: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let state = self.state()?;
        let acc = match g.filter(|o| !o.is_none()) {
            Some(g) => arrays::vec3(g, "g")?,
            None => Vector3::new(0.0, 0.0, -9.81),
        };
        if !acc.iter().all(|x| x.is_finite()) {
            return Err(value_error("`g` must be finite"));
        }
        state
            .builder
            .add_force(UniformGravity { acceleration: acc });
        let kwargs = PyDict::new(py);
        kwargs.set_item("g", vec![acc.x, acc.y, acc.z])?;
        Self::record(state, py, "add_gravity", PyTuple::empty(py), kwargs)
    }

    /// Adds a linear spring-damper on the 1-DOF joint of `body` (index or
    /// name): force −stiffness (q − rest) − damping dq/dt.
    #[pyo3(signature = (body, stiffness, damping = 0.0, rest = 0.0))]
    fn add_spring_damper(
        &mut self,
        py: Python<'_>,
        body: &Bound<'_, PyAny>,
        stiffness: f64,
        damping: f64,
        rest: f64,
    ) -> PyResult<()> {
        let state = self.state()?;
        if !(stiffness.is_finite() && damping.is_finite() && rest.is_finite()) {
            return Err(value_error("spring-damper parameters must be finite"));
        }
        let joint = Self::body_ref(state, body, "body")?;
        state.builder.add_force(SpringDamper {
            joint,
            stiffness,
            damping,
            rest,
        });
        let args = (body.clone(), stiffness, damping, rest).into_pyobject(py)?;
        Self::record(state, py, "add_spring_damper", args, PyDict::new(py))
    }

    /// Adds a constant load on `body`: `force` (N, world components) at
    /// `point` (body frame, m) and a `torque` (N m, world components).
    #[pyo3(signature = (body, force = None, point = None, torque = None))]
    fn add_body_load(
        &mut self,
        py: Python<'_>,
        body: &Bound<'_, PyAny>,
        force: Option<&Bound<'_, PyAny>>,
        point: Option<&Bound<'_, PyAny>>,
        torque: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let state = self.state()?;
        let v = |o: Option<&Bound<'_, PyAny>>, n: &str| match o.filter(|o| !o.is_none()) {
            None => Ok(Vector3::zeros()),
            Some(o) => arrays::vec3(o, n),
        };
        let (f, p, t) = (v(force, "force")?, v(point, "point")?, v(torque, "torque")?);
        if !f
            .iter()
            .chain(p.iter())
            .chain(t.iter())
            .all(|x| x.is_finite())
        {
            return Err(value_error("body load vectors must be finite"));
        }
        let id = Self::body_ref(state, body, "body")?;
        state.builder.add_force(BodyLoad::constant(id, p, f, t));
        let kwargs = PyDict::new(py);
        kwargs.set_item("force", f.as_slice().to_vec())?;
        kwargs.set_item("point", p.as_slice().to_vec())?;
        kwargs.set_item("torque", t.as_slice().to_vec())?;
        Self::record(
            state,
            py,
            "add_body_load",
            (body.clone(),).into_pyobject(py)?,
            kwargs,
        )
    }

    /// Adds a force element written in Python: `f(t, q, u)` returns the
    /// generalized forces (length nu). Slow (each evaluation takes the GIL);
    /// the model then cannot be pickled.
    fn add_force(&mut self, f: &Bound<'_, PyAny>) -> PyResult<()> {
        let state = self.state()?;
        if !f.is_callable() {
            return Err(value_error(
                "`f` must be callable: f(t, q, u) -> generalized forces",
            ));
        }
        state.builder.add_force(PyForce {
            f: f.clone().unbind(),
        });
        state.callback = Some("it holds a Python force element".into());
        Ok(())
    }

    /// Adds the contact geometry `name` of `shape` on `body` (index or
    /// name; None: the ground) at `pose` = (position (m), quaternion
    /// (w, x, y, z)) in the body frame (None: the body frame): "sphere"
    /// (`radius`), "capsule" (`radius`, `half_length`: the points within
    /// radius of the segment (0, 0, ±half_length)), "box" (`half_extents`,
    /// 3 values) or "half_space" (z ≤ 0 of the pose, outward normal +z; a
    /// ground plane). Sizes in m, finite and positive (`kane.BuildError`).
    /// Geometries are added before `add_compliant_contact`. Returns the
    /// geometry's index (that of the contact reports).
    #[pyo3(signature = (name, shape, body = None, *, radius = None, half_length = None,
        half_extents = None, pose = None))]
    #[allow(clippy::too_many_arguments)]
    fn add_contact_geometry(
        &mut self,
        py: Python<'_>,
        name: String,
        shape: &str,
        body: Option<&Bound<'_, PyAny>>,
        radius: Option<f64>,
        half_length: Option<f64>,
        half_extents: Option<&Bound<'_, PyAny>>,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let state = self.state()?;
        if state.contact.is_some() {
            return Err(BuildError::new_err(
                "add_contact_geometry after add_compliant_contact: the contact element \
                 takes the geometries added before it",
            ));
        }
        let parent = match body.filter(|o| !o.is_none()) {
            None => Parent::Ground,
            Some(b) => Parent::Body(Self::body_ref(state, b, "body")?),
        };
        let kind = contact::shape(shape, radius, half_length, half_extents)?;
        let g = contact::geometry(name.clone(), parent, placement(pose, "pose")?, kind)?;
        state.geometries.push(g);
        let kwargs = PyDict::new(py);
        kwargs.set_item("body", body)?;
        kwargs.set_item("radius", radius)?;
        kwargs.set_item("half_length", half_length)?;
        kwargs.set_item("half_extents", half_extents)?;
        kwargs.set_item("pose", pose)?;
        let args = (name, shape).into_pyobject(py)?;
        Self::record(state, py, "add_contact_geometry", args, kwargs)?;
        Ok(state.geometries.len() - 1)
    }

    /// Adds the ground plane z = `height` (m) as the contact geometry
    /// `name` (a "half_space" on the ground). Returns its index.
    #[pyo3(signature = (name = "ground", height = 0.0))]
    fn add_ground_plane(&mut self, py: Python<'_>, name: &str, height: f64) -> PyResult<usize> {
        let pose = ((0.0, 0.0, height), (1.0, 0.0, 0.0, 0.0)).into_pyobject(py)?;
        let name = name.to_string();
        self.add_contact_geometry(py, name, "half_space", None, None, None, None, Some(&pose))
    }

    /// Adds compliant contact with friction among the geometries added so
    /// far, with the laws of `contact` (a kane.CompliantContact), as a force
    /// element at this place in the model's force order. One per model.
    /// Pairs of shapes without a contact test (box–box, box–capsule) never
    /// touch: `Model.unsupported_contact_pairs` lists them.
    fn add_compliant_contact(
        &mut self,
        py: Python<'_>,
        contact: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let state = self.state()?;
        let law = contact::law(contact, "contact")?;
        if state.contact.is_some() {
            return Err(BuildError::new_err(
                "one compliant contact element per model",
            ));
        }
        if state.geometries.is_empty() {
            return Err(BuildError::new_err(
                "add_compliant_contact needs contact geometries: add them first \
                 (add_contact_geometry, add_ground_plane)",
            ));
        }
        let element = CompliantContact::with_options(
            state.geometries.clone(),
            law.normal,
            law.friction,
            law.options,
        )
        .map_err(py_err)?;
        state.builder.add_force(element.clone());
        state.contact = Some(element);
        let args = (contact.clone(),).into_pyobject(py)?;
        Self::record(state, py, "add_compliant_contact", args, PyDict::new(py))
    }

    /// Limits the revolute or prismatic joint of `body` (index or name) to
    /// `lower` ≤ x ≤ `upper` (rad or m; ±inf: one-sided), enforced by
    /// `enforcement`: a kane.SpringDamperLimit (a force element, seen by
    /// `simulate`) or a kane.ImpactLimit (applied by
    /// `simulate_with_impacts`). Errors: `kane.ImpactError` for NaN or
    /// unordered bounds.
    fn add_joint_limit(
        &mut self,
        py: Python<'_>,
        body: &Bound<'_, PyAny>,
        lower: f64,
        upper: f64,
        enforcement: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let state = self.state()?;
        let e = contact::enforcement(enforcement, "enforcement")?;
        let id = Self::body_ref(state, body, "body")?;
        let i = state.ids.iter().position(|x| *x == id).unwrap_or(0);
        let name = state.joint_names[i].clone();
        let limit = JointLimit::new(id, name, lower, upper, e).map_err(py_err)?;
        let impacts = install_joint_limits(&mut state.builder, &[limit]);
        state.impact_limits.extend(impacts);
        let args = (body.clone(), lower, upper, enforcement.clone()).into_pyobject(py)?;
        Self::record(state, py, "add_joint_limit", args, PyDict::new(py))
    }

    /// Chooses the forward-dynamics method: "auto" (the default),
    /// "mass_matrix" or "articulated_body".
    fn set_forward_dynamics(&mut self, py: Python<'_>, method: &str) -> PyResult<()> {
        let state = self.state()?;
        let m = match method {
            "auto" => ForwardDynamics::Auto,
            "mass_matrix" => ForwardDynamics::MassMatrix,
            "articulated_body" => ForwardDynamics::ArticulatedBody,
            other => {
                return Err(value_error(format!(
                    "`method` = {other:?}: expected \"auto\", \"mass_matrix\" or \"articulated_body\""
                )));
            }
        };
        state.forward_dynamics = Some(m);
        let args = (method,).into_pyobject(py)?;
        Self::record(state, py, "set_forward_dynamics", args, PyDict::new(py))
    }

    /// Number of bodies added so far.
    #[getter]
    fn num_bodies(&self) -> usize {
        self.state.as_ref().map_or(0, |s| s.ids.len())
    }

    /// Builds the model (the builder is then closed). Errors:
    /// `kane.BuildError`.
    fn build(&mut self) -> PyResult<PyModel> {
        let mut state = self.state.take().ok_or_else(closed)?;
        state.builder.add_force(JointTorques);
        let mut model = state.builder.build().map_err(py_err)?;
        if let Some(m) = state.forward_dynamics {
            model = model.with_forward_dynamics(m);
        }
        let description = match state.callback {
            Some(why) => Description::Unpicklable(why),
            None => Description::Builder { calls: state.calls },
        };
        Ok(PyModel::new(model, description).with_contact(state.contact, state.impact_limits))
    }
}
