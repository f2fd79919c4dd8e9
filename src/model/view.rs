//! The model at one state: the output of the kinematics stage
//! ([`KinematicsBuffers`], written by the evaluation's kinematics pass into
//! the workspace) and the read-only [`Kinematics`] view of it that force
//! elements, constraints and users read. It lives with the model because
//! the model's force elements take the view ([`ForceElement`](super::ForceElement)):
//! the model layer imports nothing of the evaluation, the evaluation
//! writes into this layer's types.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::{BodyId, EvalError, Model};
use crate::motion::MotionSample;
use crate::spatial::Motion;

/// A vector of `len` copies of `value`, or [`EvalError::WorkspaceTooLarge`] if
/// the allocator refuses it (instead of an abort).
pub(crate) fn buffer<T: Clone>(
    what: &'static str,
    value: T,
    len: usize,
    nu: usize,
) -> Result<Vec<T>, EvalError> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| EvalError::WorkspaceTooLarge {
            what,
            bytes: len as u128 * std::mem::size_of::<T>() as u128,
            nu,
        })?;
    v.resize(len, value);
    Ok(v)
}

/// The output of the kinematics stage: poses, velocities, partial velocity
/// tables, at the state `(t, q, u)` of the last pass. Every vector is in E
/// components; positions are relative to the computation origin O'. Read
/// through [`Kinematics::stage`] by the views and the built-in constraints.
#[derive(Debug, Clone)]
pub(crate) struct KinematicsBuffers {
    pub t: f64,
    /// The coordinates as used (quaternions normalized).
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    /// The computation origin O': absolute position of body 0's frame origin.
    pub origin: Vector3<f64>,
    /// Orientation of each body frame in E (maps body components to E).
    pub rotation: Vec<Matrix3<f64>>,
    /// Body frame origins relative to O', E components.
    pub position: Vec<Vector3<f64>>,
    /// Mass centres relative to O', E components.
    pub com: Vec<Vector3<f64>>,
    /// Inertia tensors about the mass centres in E components.
    pub inertia_world: Vec<Matrix3<f64>>,
    /// Twist of each body.
    pub twist: Vec<Motion>,
    /// Twist of each body seen from the computation frame, which translates
    /// at the constant velocity `frame_velocity`:
    /// `frame_twist = twist − (0, frame_velocity)` on body 0's subtree,
    /// formed without that subtraction; other trees on the ground are seen
    /// from E (`frame_twist = twist`). Kane's equations are the same in every such frame when
    /// no force depends on velocity (a Galilean shift); at orbital speed the
    /// frame keeps the velocity-product terms of the dynamics small. The
    /// bias accelerations are the frame's; the dynamics pair them with these
    /// twists, the views report `twist`.
    pub frame_twist: Vec<Motion>,
    /// Velocity of the computation frame, E components: zero unless body 0
    /// is on a free joint to the ground, then the velocity of that joint's
    /// translation (so that the root moves in the frame only by rotating).
    pub frame_velocity: Vector3<f64>,
    /// With body 0 on a free joint to the ground: the origin of that joint's
    /// child-side frame relative to O', the point its rotation speeds turn
    /// about (`crate::algorithms::free_root`); zero otherwise.
    pub root_point: Vector3<f64>,
    /// The part of each twist that does not multiply a generalized speed
    /// (from prescribed motion): the remainder terms `ω_t`, `v_t`.
    pub twist_remainder: Vec<Motion>,
    /// Spatial acceleration of each body with du/dt = 0, in the
    /// computation frame (with `frame_twist`; its classical point
    /// accelerations are the absolute ones).
    pub frame_bias_acceleration: Vec<Motion>,
    /// Partial twist of every generalized speed (motion subspace columns):
    /// the same for every body the speed moves.
    pub partial_twist: Vec<Motion>,
    /// Unit motion vector of each 1-DOF joint (free or prescribed); zero for
    /// other joints.
    pub joint_axis: Vec<Motion>,
    /// Value, rate and second derivative of each 1-DOF joint coordinate
    /// (the second derivative is known only when prescribed; zero otherwise).
    pub joint_sample: Vec<MotionSample>,
}

impl KinematicsBuffers {
    /// The kinematics group for `nb` bodies, `nq` coordinates, `nu` speeds.
    pub(crate) fn try_new(nb: usize, nq: usize, nu: usize) -> Result<KinematicsBuffers, EvalError> {
        Ok(KinematicsBuffers {
            t: 0.0,
            q: buffer("coordinates", 0.0, nq, nu)?,
            u: buffer("speeds", 0.0, nu, nu)?,
            origin: Vector3::zeros(),
            rotation: buffer("body rotations", Matrix3::identity(), nb, nu)?,
            position: buffer("body positions", Vector3::zeros(), nb, nu)?,
            com: buffer("mass centres", Vector3::zeros(), nb, nu)?,
            inertia_world: buffer("inertia tensors", Matrix3::zeros(), nb, nu)?,
            twist: buffer("twists", Motion::ZERO, nb, nu)?,
            frame_twist: buffer("twists in the computation frame", Motion::ZERO, nb, nu)?,
            frame_velocity: Vector3::zeros(),
            root_point: Vector3::zeros(),
            twist_remainder: buffer("twist remainders", Motion::ZERO, nb, nu)?,
            frame_bias_acceleration: buffer("bias accelerations", Motion::ZERO, nb, nu)?,
            partial_twist: buffer("partial twists", Motion::ZERO, nu, nu)?,
            joint_axis: buffer("joint axes", Motion::ZERO, nb, nu)?,
            joint_sample: buffer("joint samples", MotionSample::default(), nb, nu)?,
        })
    }
}

// Whether every entry is finite, in one branch-free pass (the ODE layer's
// check, shared).
pub(crate) use kane_ode::all_finite;

/// [`EvalError::NonFiniteState`] naming `what` and the first non-finite
/// entry of `v`, if there is one.
#[inline]
pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<(), EvalError> {
    if all_finite(v) {
        return Ok(());
    }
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

    /// The kinematics stage's output this view reads (crate-visible: by
    /// body index, relative to O', for the views and built-in constraints).
    pub(crate) fn stage(&self) -> &'a KinematicsBuffers {
        self.buf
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

    /// Velocity of the computation frame (m/s, E components): the
    /// translation rate of body 0's free joint when body 0 is on a free joint
    /// to the ground, else zero. The dynamics see body 0's subtree from this
    /// frame (see the [`kinematics`](crate::kinematics) module docs); every
    /// velocity this view reports is absolute.
    pub fn computation_frame_velocity(&self) -> Vector3<f64> {
        self.buf.frame_velocity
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
