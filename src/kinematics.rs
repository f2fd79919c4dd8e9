//! The kinematics pass: poses, velocities, partial velocity and partial
//! angular velocity tables, and the velocity-product (bias) accelerations.
//!
//! For every body `k` and generalized speed `u_r`, Kane's partial angular
//! velocity `ω_r^k = ∂ω^k/∂u_r` and partial velocity of the mass centre
//! `v_r^k = ∂v^k/∂u_r` are such that
//!
//! ```text
//! ω^k = Σ_r ω_r^k u_r + ω_t^k,     v^k = Σ_r v_r^k u_r + v_t^k,
//! ```
//!
//! where the remainders `ω_t^k`, `v_t^k` come from prescribed joint motion.
//! Internally one motion vector per speed (the joint's motion subspace in
//! world components, referred to the computation origin O') serves every body
//! the speed moves: `ω_r^k` is its angular part and `v_r^k` follows by the
//! two-point formula; bodies the speed does not move have zero entries.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use crate::Model;
use crate::error::EvalError;
use crate::model::BodyId;
use crate::motion::MotionSample;
use crate::spatial::Motion;
use crate::workspace::KinematicsBuffers;

// The pass itself lives in `algorithms/`; its old path is kept for the crate.
#[allow(unused_imports)]
pub(crate) use crate::algorithms::kinematics::forward_pass;
#[allow(unused_imports)]
pub(crate) use crate::algorithms::qdot::kinematic_equations;

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<(), EvalError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(EvalError::NonFiniteState {
            what,
            index,
            value: v[index],
        }),
    }
}

/// A read-only view of the kinematics at one state, returned by
/// [`Model::kinematics`]. All vectors are in inertial (E) components; positions
/// are absolute unless a method says otherwise.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<'a> {
    pub(crate) model: &'a Model,
    pub(crate) buf: &'a KinematicsBuffers,
}

impl<'a> Kinematics<'a> {
    /// The model.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// Time of the state, s.
    pub fn time(&self) -> f64 {
        self.buf.t
    }

    /// The coordinates as used (quaternions normalized).
    pub fn q(&self) -> &'a [f64] {
        &self.buf.q
    }

    /// The generalized speeds.
    pub fn u(&self) -> &'a [f64] {
        &self.buf.u
    }

    /// The computation origin O' (absolute position of body 0's frame origin),
    /// the point every internal position is measured from.
    pub fn computation_origin(&self) -> Vector3<f64> {
        self.buf.origin
    }

    /// Orientation of the body frame: maps body components to E components.
    pub fn rotation(&self, body: BodyId) -> Result<Rotation3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(Rotation3::from_matrix_unchecked(self.buf.rotation[k]))
    }

    /// Orientation of the body frame as a unit quaternion (w, x, y, z),
    /// converted from the rotation matrix: its sign is not continuous along
    /// a trajectory (for a free or spherical joint the state's own quaternion
    /// is in [`q`](Self::q)).
    pub fn orientation(&self, body: BodyId) -> Result<UnitQuaternion<f64>, EvalError> {
        Ok(UnitQuaternion::from_rotation_matrix(&self.rotation(body)?))
    }

    /// Absolute position of the body frame origin, m.
    pub fn origin(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.origin + self.buf.position[k])
    }

    /// Absolute position of the body's mass centre, m.
    pub fn center_of_mass(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.origin + self.buf.com[k])
    }

    /// Position of the body's mass centre relative to the computation origin
    /// O' (exact to round-off of the relative geometry, whatever the distance
    /// of the system from the inertial origin).
    pub fn center_of_mass_relative(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.com[k])
    }

    /// Angular velocity of the body in E, E components, rad/s.
    pub fn angular_velocity(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist[k].ang)
    }

    /// Velocity of the body's mass centre in E, m/s.
    pub fn velocity(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist[k].velocity_at(&self.buf.com[k]))
    }

    /// Velocity in E of the body point at `point` (body-frame components, m).
    pub fn point_velocity(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(self.buf.twist[k].velocity_at(&p))
    }

    /// Partial angular velocity `ω_r^k = ∂ω^k/∂u_r` of body `k` (E components).
    #[doc(alias = "partial_angular_velocities")]
    pub fn partial_angular_velocity(
        &self,
        body: BodyId,
        r: usize,
    ) -> Result<Vector3<f64>, EvalError> {
        Ok(self.partial_twist(body, r)?.ang)
    }

    /// Partial velocity `v_r^k = ∂v^k/∂u_r` of body `k`'s mass centre (E
    /// components).
    #[doc(alias = "partial_velocities")]
    pub fn partial_velocity(&self, body: BodyId, r: usize) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.partial_twist(body, r)?.velocity_at(&self.buf.com[k]))
    }

    /// Partial velocity of the body point at `point` (body-frame components).
    pub fn partial_velocity_of_point(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
        r: usize,
    ) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(self.partial_twist(body, r)?.velocity_at(&p))
    }

    /// Remainder `ω_t^k` of the angular velocity (from prescribed motion):
    /// `ω^k = Σ_r ω_r^k u_r + ω_t^k`.
    pub fn angular_velocity_remainder(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist_remainder[k].ang)
    }

    /// Remainder `v_t^k` of the mass-centre velocity (from prescribed motion):
    /// `v^k = Σ_r v_r^k u_r + v_t^k`.
    pub fn velocity_remainder(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist_remainder[k].velocity_at(&self.buf.com[k]))
    }

    /// Value, rate and (for prescribed joints) second derivative of body
    /// `k`'s joint coordinate; `None` for joints that are not 1-DOF.
    pub fn joint_coordinate(&self, body: BodyId) -> Result<Option<MotionSample>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.model.joints[k]
            .joint
            .kind
            .one_dof()
            .map(|_| self.buf.joint_sample[k]))
    }

    fn partial_twist(&self, body: BodyId, r: usize) -> Result<Motion, EvalError> {
        let k = self.model.check_body(body)?;
        self.model.check_speed(r)?;
        Ok(if self.model.supports(self.model.speed_body[r], k) {
            self.buf.partial_twist[r]
        } else {
            Motion::ZERO
        })
    }
}
