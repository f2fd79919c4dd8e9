//! Contact parameters from Python: `kane.CompliantContact` (the Hunt–Crossley
//! normal law and regularized Coulomb friction), `kane.PointContact` (a
//! unilateral contact for rigid impacts), `kane.SpringDamperLimit` and
//! `kane.ImpactLimit` (how a joint limit is enforced), and the contact
//! geometry of `ModelBuilder.add_contact_geometry`.
//!
//! Each class is a validated description (its parameters checked by the
//! library's constructors on creation) that pickles by its arguments.

use kane::contact::{
    ContactGeometry, ContactOptions, HuntCrossley, ImpactLaw, LimitEnforcement, RegularizedCoulomb,
    Shape,
};
use kane::{BodyId, Model, Parent};
use nalgebra::{Isometry3, Vector3};
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::{py_err, value_error};

/// Compliant contact between the contact geometries of a model: normal
/// force `f_n = max(0, k δⁿ (1 + c δ̇))` (Hunt–Crossley; penetration δ in
/// m, its rate δ̇ in m/s, positive while approaching; it never pulls) and
/// regularized Coulomb friction `f_t = −μ f_n v_t / √(|v_t|² + v_s²)` (slip
/// velocity `v_t`, m/s).
///
/// Parameters: `stiffness` k (N/mⁿ, finite, > 0), `exponent` n (finite,
/// ≥ 1; 1.5 is Hertz's sphere on a plane), `dissipation` c (s/m, finite,
/// ≥ 0; a restitution e at impact speed v needs c ≈ 3 (1 − e) / (2 v)),
/// `friction` μ (finite, ≥ 0), `transition_speed` v_s (m/s, finite, > 0:
/// below it friction is a viscous drag μ f_n / v_s; a body at rest on a
/// slope creeps at about v_s tan θ / √(μ² − tan² θ)), `adjacent_bodies`
/// (test geometries on a body against its parent's; default False).
/// Errors: `kane.BuildError` naming the parameter.
///
/// Integrators: "radau" at any stiffness; the explicit methods for
/// k up to about 1e6–1e8 N/mⁿ on kilogram bodies with v_s ≥ 1e-3 m/s.
#[pyclass(module = "kane._kane", name = "CompliantContact", frozen)]
#[derive(Clone)]
pub struct PyCompliantContact {
    /// The normal law.
    pub normal: HuntCrossley,
    /// The friction law.
    pub friction: RegularizedCoulomb,
    /// Pair options.
    pub options: ContactOptions,
}

#[pymethods]
impl PyCompliantContact {
    #[new]
    #[pyo3(signature = (stiffness, exponent = 1.5, dissipation = 0.0, friction = 0.0,
        transition_speed = 1e-3, adjacent_bodies = false))]
    fn new(
        stiffness: f64,
        exponent: f64,
        dissipation: f64,
        friction: f64,
        transition_speed: f64,
        adjacent_bodies: bool,
    ) -> PyResult<Self> {
        Ok(PyCompliantContact {
            normal: HuntCrossley::new(stiffness, exponent, dissipation).map_err(py_err)?,
            friction: RegularizedCoulomb::new(friction, transition_speed).map_err(py_err)?,
            options: ContactOptions { adjacent_bodies },
        })
    }

    /// Stiffness k, N/mⁿ.
    #[getter]
    fn stiffness(&self) -> f64 {
        self.normal.stiffness()
    }

    /// Exponent n.
    #[getter]
    fn exponent(&self) -> f64 {
        self.normal.exponent()
    }

    /// Dissipation c, s/m.
    #[getter]
    fn dissipation(&self) -> f64 {
        self.normal.dissipation()
    }

    /// Friction coefficient μ.
    #[getter]
    fn friction(&self) -> f64 {
        self.friction.friction()
    }

    /// Transition speed v_s, m/s.
    #[getter]
    fn transition_speed(&self) -> f64 {
        self.friction.transition_speed()
    }

    /// Whether geometries on a body are tested against its parent's.
    #[getter]
    fn adjacent_bodies(&self) -> bool {
        self.options.adjacent_bodies
    }

    fn __getnewargs__(&self) -> (f64, f64, f64, f64, f64, bool) {
        (
            self.stiffness(),
            self.exponent(),
            self.dissipation(),
            self.friction(),
            self.transition_speed(),
            self.adjacent_bodies(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.CompliantContact(stiffness={:?}, exponent={:?}, dissipation={:?}, \
             friction={:?}, transition_speed={:?}, adjacent_bodies={})",
            self.stiffness(),
            self.exponent(),
            self.dissipation(),
            self.friction(),
            self.transition_speed(),
            if self.adjacent_bodies() {
                "True"
            } else {
                "False"
            }
        )
    }
}

/// A unilateral contact for rigid impacts (`kane.simulate_with_impacts`):
/// the point `point` (m, body frame) of body `body` (its name) may not go
/// below the plane `normal · x = offset` (`normal` in world components,
/// normalized here, pointing to the free side; `offset` in m). Its gap is
/// `normal · p − offset`. Impact law: restitution `e` in [0, 1] (Poisson's
/// hypothesis on the whole impulse; a frictionless ball rebounds at exactly
/// −e times its impact speed) and Coulomb friction `μ` ≥ 0 at the impulse
/// level. A sphere of radius r on the ground z = h is its centre
/// (`point` = the centre, `offset` = h + r): exact for the gap whatever the
/// rotation; with friction, the slip is that of the centre.
/// Errors: `kane.ImpactError` for a bad coefficient, a zero or non-finite
/// normal, a non-finite point or offset; the body name is checked against
/// the model by `simulate_with_impacts` (`ValueError`).
#[pyclass(module = "kane._kane", name = "PointContact", frozen)]
#[derive(Clone)]
pub struct PyPointContact {
    /// Body name.
    #[pyo3(get)]
    pub body: String,
    /// The point, body frame, m.
    pub point: Vector3<f64>,
    /// The unit normal, world components.
    pub normal: Vector3<f64>,
    /// Plane offset, m.
    #[pyo3(get)]
    pub offset: f64,
    /// The impact law.
    pub law: ImpactLaw,
}

#[pymethods]
impl PyPointContact {
    #[new]
    #[pyo3(signature = (body, point = None, normal = None, offset = 0.0, restitution = 0.0,
        friction = 0.0))]
    fn new(
        body: String,
        point: Option<&Bound<'_, PyAny>>,
        normal: Option<&Bound<'_, PyAny>>,
        offset: f64,
        restitution: f64,
        friction: f64,
    ) -> PyResult<Self> {
        let point = match point.filter(|o| !o.is_none()) {
            Some(p) => arrays::vec3(p, "point")?,
            None => Vector3::zeros(),
        };
        let normal = match normal.filter(|o| !o.is_none()) {
            Some(n) => arrays::vec3(n, "normal")?,
            None => Vector3::z(),
        };
        let law = ImpactLaw::new(restitution, friction).map_err(py_err)?;
        // The library's own checks of the point, normal and offset, on a
        // probe body (the real one is known with the model).
        let probe = kane::contact::UnilateralContact::point_on_plane(
            probe_body(),
            point,
            normal,
            offset,
            law,
        )
        .map_err(py_err)?;
        Ok(PyPointContact {
            body,
            point,
            normal: *probe.normal(),
            offset,
            law,
        })
    }

    /// The point, body frame, m.
    #[getter]
    fn point(&self) -> (f64, f64, f64) {
        (self.point.x, self.point.y, self.point.z)
    }

    /// The unit normal, world components.
    #[getter]
    fn normal(&self) -> (f64, f64, f64) {
        (self.normal.x, self.normal.y, self.normal.z)
    }

    /// Coefficient of restitution e.
    #[getter]
    fn restitution(&self) -> f64 {
        self.law.restitution()
    }

    /// Coefficient of friction μ.
    #[getter]
    fn friction(&self) -> f64 {
        self.law.friction()
    }

    #[allow(clippy::type_complexity)]
    fn __getnewargs__(&self) -> (String, (f64, f64, f64), (f64, f64, f64), f64, f64, f64) {
        (
            self.body.clone(),
            self.point(),
            self.normal(),
            self.offset,
            self.restitution(),
            self.friction(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.PointContact({:?}, point={:?}, normal={:?}, offset={:?}, restitution={:?}, friction={:?})",
            self.body,
            self.point(),
            self.normal(),
            self.offset,
            self.restitution(),
            self.friction()
        )
    }
}

impl PyPointContact {
    /// The library's contact on `model`'s body of this name.
    pub fn resolve(&self, model: &Model) -> PyResult<kane::contact::UnilateralContact> {
        let body = model.body_id(&self.body).ok_or_else(|| {
            let names: Vec<String> = model
                .body_ids()
                .filter_map(|id| model.body(id).ok().map(|b| b.name().to_string()))
                .collect();
            value_error(format!(
                "PointContact: no body named `{}`; the bodies are {names:?}",
                self.body
            ))
        })?;
        kane::contact::UnilateralContact::point_on_plane(
            body,
            self.point,
            self.normal,
            self.offset,
            self.law,
        )
        .map_err(py_err)
    }
}

/// A body id used only to run the library's parameter checks.
fn probe_body() -> BodyId {
    let mut b = kane::ModelBuilder::new();
    b.add_body(
        kane::Body::point_mass("probe", 1.0).expect("a unit point mass is valid"),
        Parent::Ground,
        kane::Joint::fixed("probe"),
    )
    .expect("one body on the ground is valid")
}

/// A joint limit enforced by a one-sided spring-damper acting only beyond
/// the bound: `τ = max(0, k δ − c ẋ)` at the lower bound (δ = lower − x),
/// `τ = −max(0, k δ + c ẋ)` at the upper one. `stiffness` k in N m/rad
/// (revolute) or N/m (prismatic), finite and > 0; `damping` c in
/// N m s/rad or N s/m, finite and ≥ 0. Stiff limits make the equations
/// stiff: with the explicit methods keep the step below about 0.1 √(I/k),
/// or use "radau". Errors: `kane.ImpactError`.
#[pyclass(module = "kane._kane", name = "SpringDamperLimit", frozen)]
#[derive(Clone)]
pub struct PySpringDamperLimit {
    /// Stiffness k.
    #[pyo3(get)]
    pub stiffness: f64,
    /// Damping c.
    #[pyo3(get)]
    pub damping: f64,
}

#[pymethods]
impl PySpringDamperLimit {
    #[new]
    #[pyo3(signature = (stiffness, damping = 0.0))]
    fn new(stiffness: f64, damping: f64) -> PyResult<Self> {
        let l = PySpringDamperLimit { stiffness, damping };
        check_enforcement(l.enforcement())?;
        Ok(l)
    }

    fn __getnewargs__(&self) -> (f64, f64) {
        (self.stiffness, self.damping)
    }

    fn __repr__(&self) -> String {
        format!(
            "kane.SpringDamperLimit(stiffness={:?}, damping={:?})",
            self.stiffness, self.damping
        )
    }
}

impl PySpringDamperLimit {
    fn enforcement(&self) -> LimitEnforcement {
        LimitEnforcement::SpringDamper {
            stiffness: self.stiffness,
            damping: self.damping,
        }
    }
}

/// A joint limit enforced as a rigid impact with restitution `e` in
/// [0, 1]: the joint speed reverses to −e times its value, by the
/// generalized impulse equations; applied by `kane.simulate_with_impacts`
/// (plain `simulate` does not see it). Errors: `kane.ImpactError`.
#[pyclass(module = "kane._kane", name = "ImpactLimit", frozen)]
#[derive(Clone)]
pub struct PyImpactLimit {
    /// Coefficient of restitution e.
    #[pyo3(get)]
    pub restitution: f64,
}

#[pymethods]
impl PyImpactLimit {
    #[new]
    fn new(restitution: f64) -> PyResult<Self> {
        check_enforcement(LimitEnforcement::Impact { restitution })?;
        Ok(PyImpactLimit { restitution })
    }

    fn __getnewargs__(&self) -> (f64,) {
        (self.restitution,)
    }

    fn __repr__(&self) -> String {
        format!("kane.ImpactLimit(restitution={:?})", self.restitution)
    }
}

/// Validates an enforcement with the library's rule (on a probe limit).
fn check_enforcement(e: LimitEnforcement) -> PyResult<()> {
    kane::contact::JointLimit::new(probe_body(), "limit", 0.0, 1.0, e)
        .map(|_| ())
        .map_err(py_err)
}

/// The enforcement a Python object describes: `kane.SpringDamperLimit` or
/// `kane.ImpactLimit`.
pub fn enforcement(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<LimitEnforcement> {
    if let Ok(l) = obj.cast::<PySpringDamperLimit>() {
        return Ok(l.get().enforcement());
    }
    if let Ok(l) = obj.cast::<PyImpactLimit>() {
        return Ok(LimitEnforcement::Impact {
            restitution: l.get().restitution,
        });
    }
    Err(value_error(format!(
        "`{name}` must be kane.SpringDamperLimit or kane.ImpactLimit"
    )))
}

/// The contact law a Python object describes (`kane.CompliantContact`).
pub fn law(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<PyCompliantContact> {
    obj.cast::<PyCompliantContact>()
        .map(|c| c.get().clone())
        .map_err(|_| value_error(format!("`{name}` must be a kane.CompliantContact")))
}

/// The shape of `ModelBuilder.add_contact_geometry`'s arguments.
pub fn shape(
    kind: &str,
    radius: Option<f64>,
    half_length: Option<f64>,
    half_extents: Option<&Bound<'_, PyAny>>,
) -> PyResult<Shape> {
    let need = |v: Option<f64>, what: &str| {
        v.ok_or_else(|| value_error(format!("a {kind} needs `{what}` (m)")))
    };
    let unused = |present: bool, what: &str| {
        if present {
            Err(value_error(format!("a {kind} takes no `{what}`")))
        } else {
            Ok(())
        }
    };
    let extents = half_extents.filter(|o| !o.is_none());
    Ok(match kind {
        "sphere" => {
            unused(half_length.is_some(), "half_length")?;
            unused(extents.is_some(), "half_extents")?;
            Shape::Sphere {
                radius: need(radius, "radius")?,
            }
        }
        "capsule" => {
            unused(extents.is_some(), "half_extents")?;
            Shape::Capsule {
                radius: need(radius, "radius")?,
                half_length: need(half_length, "half_length")?,
            }
        }
        "box" => {
            unused(radius.is_some(), "radius")?;
            unused(half_length.is_some(), "half_length")?;
            let h = extents.ok_or_else(|| value_error("a box needs `half_extents` (m)"))?;
            Shape::Box {
                half_extents: arrays::vec3(h, "half_extents")?,
            }
        }
        "half_space" => {
            unused(radius.is_some(), "radius")?;
            unused(half_length.is_some(), "half_length")?;
            unused(extents.is_some(), "half_extents")?;
            Shape::HalfSpace
        }
        other => {
            return Err(value_error(format!(
                "`shape` = {other:?}: expected \"sphere\", \"capsule\", \"box\" or \"half_space\""
            )));
        }
    })
}

/// A geometry, its parameters checked by the library (`kane.BuildError`).
pub fn geometry(
    name: String,
    parent: Parent,
    pose: Isometry3<f64>,
    shape: Shape,
) -> PyResult<ContactGeometry> {
    ContactGeometry::new(name, parent, pose, shape).map_err(py_err)
}
