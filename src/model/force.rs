//! Force elements: what contributes to the generalized active forces F_r.
//!
//! A force element reads the kinematics of the current state and adds forces,
//! torques and joint forces into a [`ForceAccumulator`]. The generalized active
//! force of a force `F` applied at a body point `P` is `F_r = v_r^P · F`, of a
//! torque `T` on body `k` it is `F_r = ω_r^k · T`; the accumulator forms these
//! sums without the element having to know about partial velocities.

use std::fmt;

use nalgebra::Vector3;

use super::view::Kinematics;
use crate::model::BodyId;
use crate::model::EvalError;
pub use crate::model::force_derivatives::ForceDerivatives;
use crate::spatial::Force;

/// A source of applied forces. Implement it to add your own (aerodynamic
/// drag, thrusters, contact, a controller's joint torques, ...).
///
/// `accumulate` is called once per evaluation of the equations of motion; it
/// must not allocate if the evaluation is to stay allocation-free.
pub trait ForceElement: Send + Sync + fmt::Debug {
    /// Adds this element's forces at the state `kin` into `forces`.
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError>;

    /// Potential energy of a conservative element at `kin`, J; `None` (the
    /// default) for elements that have none.
    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let _ = kin;
        Ok(None)
    }

    /// Whether this element is a gravity field: the elements that answer
    /// `true` ([`UniformGravity`], [`CentralGravity`](crate::gravity::CentralGravity))
    /// are the ones [`Model::generalized_gravity`](crate::Model::generalized_gravity)
    /// evaluates. The default is `false`; a user's own gravity model (a
    /// field that depends on the configuration alone) may answer `true`.
    fn is_gravity(&self) -> bool {
        false
    }

    /// Adds how this element's forces change with the state into `d`, for
    /// the exact derivatives of the dynamics
    /// ([`Model::inverse_dynamics_derivatives`](crate::Model::inverse_dynamics_derivatives)):
    /// a uniform field, or generalized stiffness and damping (see
    /// [`ForceDerivatives`]). The default refuses with
    /// [`EvalError::DerivativesUnavailable`] naming the element's type: the
    /// derivatives never fall back to finite differences silently.
    fn add_derivatives(
        &self,
        kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        let _ = (kin, d);
        Err(EvalError::DerivativesUnavailable {
            element: std::any::type_name::<Self>().to_owned(),
            reason: "the element does not implement ForceElement::add_derivatives",
        })
    }

    /// Adds the element's generalized time rate `∂F/∂t` at fixed q and u
    /// into `d` ([`ForceDerivatives::add_generalized_time_rate`]), for the
    /// explicit time derivatives of the dynamics
    /// ([`DynamicsDerivatives::tau_wrt_t`](crate::DynamicsDerivatives::tau_wrt_t));
    /// called after [`ForceElement::add_derivatives`] succeeded. A
    /// time-invariant element (its forces a function of q and u alone, or
    /// a uniform field) implements it as `Ok(())`. The default states
    /// nothing, so the time dependence is unknown: the time derivatives
    /// are then unavailable, their accessors answering
    /// [`EvalError::DerivativesUnavailable`] naming the element's type (the
    /// derivatives with respect to q and u stay available); never a silent
    /// zero.
    fn add_time_derivative(
        &self,
        kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        let _ = kin;
        d.time_dependence_unknown(std::any::type_name::<Self>());
        Ok(())
    }

    /// The element in a closed form the code generator ([`crate::codegen`])
    /// emits as arithmetic. `None` (the default: closures, contact, central
    /// gravity) means generating code for a model with it is refused
    /// ([`CodegenError::UnsupportedForceElement`](crate::codegen::CodegenError::UnsupportedForceElement)).
    fn closed_form(&self) -> Option<ForceForm> {
        None
    }
}

/// A force element in closed form (see [`ForceElement::closed_form`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ForceForm {
    /// [`UniformGravity`].
    UniformGravity(UniformGravity),
    /// [`SpringDamper`].
    SpringDamper(SpringDamper),
}

/// Collects the forces of the force elements: a wrench per body and a
/// generalized force per speed.
#[derive(Debug)]
pub struct ForceAccumulator<'a> {
    pub(crate) kin: Kinematics<'a>,
    pub(crate) wrenches: &'a mut [Force],
    pub(crate) generalized: &'a mut [f64],
    /// Joint forces on prescribed coordinates, per body: taken up by the
    /// drive, they enter only the drive forces reported by the dynamics.
    pub(crate) on_prescribed: &'a mut [f64],
    /// The free-falling frame's acceleration, when the evaluation allows
    /// one: a force element may take a uniform field `m a` out of its
    /// forces on body 0's subtree and add `a` here (see
    /// [`CentralGravity`](crate::gravity::CentralGravity)); the solve adds
    /// it back to the root's translation.
    pub(crate) frame_acceleration: Option<&'a mut Vector3<f64>>,
}

impl ForceAccumulator<'_> {
    /// Whether this evaluation runs in a free-falling frame a force element
    /// may use (body 0 on a free joint, the tree's own solve).
    pub(crate) fn free_fall(&self) -> bool {
        self.frame_acceleration.is_some()
    }

    /// Adds `a` to the free-falling frame's acceleration: the caller has
    /// left `m_b a` out of its force on every body `b` of body 0's subtree.
    pub(crate) fn add_frame_acceleration(&mut self, a: &Vector3<f64>) {
        if let Some(f) = self.frame_acceleration.as_deref_mut() {
            *f += a;
        }
    }

    /// Adds the force `force` (N, E components) acting at the body point
    /// `point` (body-frame components, m).
    pub fn add_force_at_point(
        &mut self,
        body: BodyId,
        force: &Vector3<f64>,
        point: &Vector3<f64>,
    ) -> Result<(), EvalError> {
        let k = self.kin.model.check_body(body)?;
        let p = self.kin.buf.position[k] + self.kin.buf.rotation[k] * point;
        self.wrenches[k] += Force::at_point(*force, &p);
        Ok(())
    }

    /// Adds the force `force` (N, E components) acting at the body's mass centre.
    pub fn add_force_at_center_of_mass(
        &mut self,
        body: BodyId,
        force: &Vector3<f64>,
    ) -> Result<(), EvalError> {
        let k = self.kin.model.check_body(body)?;
        self.wrenches[k] += Force::at_point(*force, &self.kin.buf.com[k]);
        Ok(())
    }

    /// Adds a pure torque `torque` (N m, E components) on the body.
    pub fn add_torque(&mut self, body: BodyId, torque: &Vector3<f64>) -> Result<(), EvalError> {
        let k = self.kin.model.check_body(body)?;
        self.wrenches[k].ang += torque;
        Ok(())
    }

    /// Adds `value` to the generalized active force of speed `r` (a joint
    /// torque or force acting between a joint's parent and child).
    pub fn add_generalized_force(&mut self, r: usize, value: f64) -> Result<(), EvalError> {
        self.kin.model.check_speed(r)?;
        self.generalized[r] += value;
        Ok(())
    }

    /// Adds a force or torque `value` along body `joint`'s 1-DOF coordinate
    /// (N m for revolute, N for prismatic joints). On a prescribed coordinate
    /// it does not change the motion: the drive takes it up, and the drive
    /// forces of [`Dynamics::drive_forces`](crate::Dynamics::drive_forces)
    /// are net of it.
    pub fn add_joint_force(&mut self, joint: BodyId, value: f64) -> Result<(), EvalError> {
        let k = self.kin.model.check_body(joint)?;
        let j = &self.kin.model.joints[k];
        match j.joint.kind.one_dof() {
            Some(_) => {
                if j.nu == 1 {
                    self.generalized[j.u_offset] += value;
                } else {
                    self.on_prescribed[k] += value;
                }
                Ok(())
            }
            None => Err(EvalError::InvalidParameter {
                context: format!("joint `{}`", j.joint.name),
                name: "joint force",
                value,
                reason: "add_joint_force needs a revolute or prismatic joint; use add_generalized_force",
            }),
        }
    }
}

/// Uniform gravity `g` (m/s², E components) on every body:
/// `F_r = Σ_k v_r^k · m_k g`, potential energy `V = −Σ_k m_k g · r_k` with
/// `r_k` measured from the inertial origin (far from it, `V` is large and
/// `T + V` keeps fewer digits of `T`: compare energy differences). The
/// inverse dynamics folds it into the ground's acceleration instead of
/// evaluating it per body (see [`crate::inverse_dynamics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformGravity {
    /// Gravitational acceleration, m/s², E components (e.g. (0, 0, −9.81)).
    pub acceleration: Vector3<f64>,
}

impl ForceElement for UniformGravity {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        for (k, body) in kin.model.bodies.iter().enumerate() {
            forces.wrenches[k] += Force::at_point(self.acceleration * body.mass(), &kin.buf.com[k]);
        }
        Ok(())
    }

    fn is_gravity(&self) -> bool {
        true
    }

    fn closed_form(&self) -> Option<ForceForm> {
        Some(ForceForm::UniformGravity(*self))
    }

    /// Exact: the field `m_k g` at every mass centre moves with the bodies.
    fn add_derivatives(
        &self,
        _kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        d.add_uniform_field(&self.acceleration);
        Ok(())
    }

    /// Time-invariant: the field is constant and moves with the bodies
    /// (the derivative pass carries that).
    fn add_time_derivative(
        &self,
        _kin: &Kinematics<'_>,
        _d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }

    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let v = kin
            .model
            .bodies
            .iter()
            .zip(&kin.buf.com)
            .map(|(b, c)| -b.mass() * self.acceleration.dot(&(kin.buf.origin + c)))
            .sum();
        Ok(Some(v))
    }
}

/// The force elements as the inverse dynamics evaluates them: every
/// [`UniformGravity`] summed into one acceleration `g`, which the recursion
/// folds into the ground's spatial acceleration (`a_ground = (0, −g)`, as
/// Pinocchio's `rnea` does) instead of adding `m_k g` at every mass centre,
/// and the other elements in their order. Only the crate's own
/// `UniformGravity` is recognized (by its type): any other element, a
/// user's uniform field included, keeps its per-body forces.
#[derive(Debug, Clone, Default)]
pub(crate) struct FoldedForces {
    /// Σ g of the model's `UniformGravity` elements, m/s², E components.
    pub uniform_gravity: Vector3<f64>,
    /// The elements that are not `UniformGravity`, in the model's order.
    pub others: Vec<std::sync::Arc<dyn ForceElement>>,
}

impl FoldedForces {
    /// Adds `element` (the model's next force element).
    pub(crate) fn push<E: ForceElement + 'static>(&mut self, element: &std::sync::Arc<E>) {
        match (element.as_ref() as &dyn std::any::Any).downcast_ref::<UniformGravity>() {
            Some(g) => self.uniform_gravity += g.acceleration,
            None => self.others.push(element.clone()),
        }
    }
}

/// The signature of a body load function: force (N) and torque (N m), E
/// components, at the state `kin` for the body.
pub type LoadFn = dyn Fn(&Kinematics<'_>, BodyId) -> (Vector3<f64>, Vector3<f64>) + Send + Sync;

/// A force at a body point and a torque on the body, constant or a function
/// of time and state.
pub struct BodyLoad {
    body: BodyId,
    point: Vector3<f64>,
    load: Box<LoadFn>,
}

impl fmt::Debug for BodyLoad {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("BodyLoad")
            .field("body", &self.body)
            .field("point", &self.point)
            .finish_non_exhaustive()
    }
}

impl BodyLoad {
    /// A constant force (N, E components) at `point` (body frame, m) and a
    /// constant torque (N m, E components).
    pub fn constant(
        body: BodyId,
        point: Vector3<f64>,
        force: Vector3<f64>,
        torque: Vector3<f64>,
    ) -> BodyLoad {
        BodyLoad {
            body,
            point,
            load: Box::new(move |_, _| (force, torque)),
        }
    }

    /// A force at `point` (body frame, m) and a torque, both given by `load`
    /// from the state (time, coordinates, the body's motion: see
    /// [`Kinematics`]).
    pub fn from_fn(
        body: BodyId,
        point: Vector3<f64>,
        load: impl Fn(&Kinematics<'_>, BodyId) -> (Vector3<f64>, Vector3<f64>) + Send + Sync + 'static,
    ) -> BodyLoad {
        BodyLoad {
            body,
            point,
            load: Box::new(load),
        }
    }
}

impl ForceElement for BodyLoad {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        // Non-finite loads are reported, with the body's name, by the
        // evaluation's check of all accumulated forces.
        let (f, tq) = (self.load)(kin, self.body);
        forces.add_force_at_point(self.body, &f, &self.point)?;
        forces.add_torque(self.body, &tq)
    }
}

/// The signature of a joint force law: `(t, q, dq/dt) -> force`.
pub type JointForceFn = dyn Fn(f64, f64, f64) -> f64 + Send + Sync;

/// A torque (revolute) or force (prismatic) on a 1-DOF joint as a function of
/// time, the joint coordinate and its rate: a motor, a controller.
pub struct JointForce {
    joint: BodyId,
    law: Box<JointForceFn>,
}

impl fmt::Debug for JointForce {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("JointForce")
            .field("joint", &self.joint)
            .finish_non_exhaustive()
    }
}

impl JointForce {
    /// The force law `law(t, q, dq/dt)` on body `joint`'s joint.
    pub fn new(
        joint: BodyId,
        law: impl Fn(f64, f64, f64) -> f64 + Send + Sync + 'static,
    ) -> JointForce {
        JointForce {
            joint,
            law: Box::new(law),
        }
    }
}

impl ForceElement for JointForce {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let s = joint_sample(kin, self.joint)?;
        let f = (self.law)(kin.time(), s.position, s.velocity);
        forces.add_joint_force(self.joint, f)
    }
}

/// A linear spring-damper on a 1-DOF joint coordinate:
/// `force = −stiffness (q − rest) − damping dq/dt`, potential energy
/// `½ stiffness (q − rest)²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    /// The body whose joint the element acts on.
    pub joint: BodyId,
    /// Stiffness, N m/rad (revolute) or N/m (prismatic).
    pub stiffness: f64,
    /// Damping, N m s/rad or N s/m.
    pub damping: f64,
    /// Coordinate at which the spring is relaxed.
    pub rest: f64,
}

fn joint_sample(
    kin: &Kinematics<'_>,
    joint: BodyId,
) -> Result<crate::motion::MotionSample, EvalError> {
    kin.joint_coordinate(joint)?
        .ok_or_else(|| EvalError::InvalidParameter {
            context: format!("joint `{}`", kin.model.joints[joint.index].joint.name),
            name: "joint",
            value: joint.index as f64,
            reason: "joint force elements need a revolute or prismatic joint",
        })
}

impl ForceElement for SpringDamper {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let s = joint_sample(kin, self.joint)?;
        let f = -self.stiffness * (s.position - self.rest) - self.damping * s.velocity;
        forces.add_joint_force(self.joint, f)
    }

    fn closed_form(&self) -> Option<ForceForm> {
        Some(ForceForm::SpringDamper(*self))
    }

    /// `∂F/∂q = −stiffness`, `∂F/∂(dq/dt) = −damping` on the joint's speed
    /// (nothing on a prescribed joint: its drive takes the force up).
    fn add_derivatives(
        &self,
        _kin: &Kinematics<'_>,
        d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        if let Some(r) = d.one_dof_speed(self.joint)? {
            d.add_generalized_stiffness(r, r, -self.stiffness)?;
            d.add_generalized_damping(r, r, -self.damping)?;
        }
        Ok(())
    }

    /// Time-invariant: a function of the joint's own q and u (on a
    /// prescribed joint the drive takes the force up: no generalized force).
    fn add_time_derivative(
        &self,
        _kin: &Kinematics<'_>,
        _d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }

    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let s = joint_sample(kin, self.joint)?;
        let d = s.position - self.rest;
        Ok(Some(0.5 * self.stiffness * d * d))
    }
}
