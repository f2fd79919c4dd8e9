//! States by name: build and read `q`, `u` and `y = (q, u)` joint by joint,
//! by joint name or [`BodyId`], instead of slicing `q[3..7]` and `nq + i`
//! by hand.
//!
//! ```
//! use kane::{Body, Joint, ModelBuilder, Parent, State};
//! use nalgebra::{UnitQuaternion, Vector3};
//! let mut b = ModelBuilder::new();
//! let base = b.add_body(Body::sphere("base", 10.0, 0.5)?, Parent::Ground, Joint::free("float"))?;
//! let arm = Body::slender_rod("arm", 1.0, 1.0, Vector3::x())?
//!     .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))?;
//! b.add_body(arm, base, Joint::revolute("shoulder", Vector3::z()))?;
//! let model = b.build()?;
//!
//! let mut state = State::new(&model); // neutral q, zero u
//! let attitude = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5);
//! state.set_free_pose("float", Vector3::new(1.0, 2.0, 3.0), attitude)?;
//! state.set_free_velocity(base, Vector3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.2))?;
//! state.set_coordinate("shoulder", 0.3)?;
//! state.set_rate("shoulder", -0.1)?;
//! assert_eq!(state.y(), &[1.0, 2.0, 3.0, attitude.w, 0.0, 0.0, attitude.k, 0.3,
//!                         0.1, 0.0, 0.0, 0.0, 0.0, 0.2, -0.1]);
//! assert_eq!(state.coordinate("shoulder")?, 0.3);
//! let offsets = model.state_offsets(model.joint_id("shoulder").unwrap())?;
//! assert_eq!((offsets.q, offsets.u, offsets.y_u), (7..8, 6..7, 14..15));
//! // A hinge has no pose: a typed error names the joint and its kind.
//! assert!(state.set_free_pose("shoulder", Vector3::zeros(), attitude).is_err());
//! # Ok::<(), kane::Error>(())
//! ```

use std::ops::Range;

use nalgebra::{Quaternion, UnitQuaternion, Vector2, Vector3};

use crate::model::EvalError;
use crate::model::{BodyId, JointKind, Model};

/// A joint named by its [`BodyId`] or by its name (`&str`, `String`).
pub trait JointRef {
    /// The body whose joint this names, in `model`. Errors:
    /// [`EvalError::UnknownName`], [`EvalError::ForeignBody`].
    fn resolve(&self, model: &Model) -> Result<BodyId, EvalError>;
}

impl JointRef for BodyId {
    fn resolve(&self, model: &Model) -> Result<BodyId, EvalError> {
        model.check_body(*self).map(|_| *self)
    }
}

impl JointRef for &str {
    fn resolve(&self, model: &Model) -> Result<BodyId, EvalError> {
        model.joint_id(self).ok_or_else(|| EvalError::UnknownName {
            name: (*self).to_owned(),
        })
    }
}

impl JointRef for String {
    fn resolve(&self, model: &Model) -> Result<BodyId, EvalError> {
        self.as_str().resolve(model)
    }
}

/// Where one joint's coordinates and speeds sit: in `q`, in `u`, and in
/// `y = (q, u)` (`y_q` = `q`, `y_u` = `nq + u`). Empty ranges for a
/// prescribed or fixed joint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JointOffsets {
    /// The joint's coordinates in q.
    pub q: Range<usize>,
    /// The joint's speeds in u.
    pub u: Range<usize>,
    /// The joint's coordinates in y.
    pub y_q: Range<usize>,
    /// The joint's speeds in y.
    pub y_u: Range<usize>,
}

impl Model {
    /// The offsets of body `id`'s joint in q, u and y = (q, u).
    pub fn state_offsets(&self, id: BodyId) -> Result<JointOffsets, EvalError> {
        let (q, u) = (self.q_range(id)?, self.u_range(id)?);
        Ok(JointOffsets {
            y_q: q.clone(),
            y_u: self.nq + u.start..self.nq + u.end,
            q,
            u,
        })
    }
}

/// A state `y = (q, u)` of one model, read and written joint by joint in the
/// model's conventions (see [`JointKind`]): a free joint's position (parent
/// joint-frame components, m) and orientation (unit quaternion), velocity
/// (parent joint-frame components, m/s) and angular velocity (child-side
/// joint-frame components, rad/s); a revolute or prismatic joint's
/// coordinate (rad or m) and rate; a spherical joint's orientation and
/// angular velocity; a planar joint's pose `(x, y, θ)` and speeds. A joint
/// of another kind than the accessor's, or a prescribed one (it has no entry in q or u), is refused with
/// [`EvalError::JointKindMismatch`].
#[derive(Debug, Clone)]
pub struct State<'m> {
    model: &'m Model,
    y: Vec<f64>,
}

impl<'m> State<'m> {
    /// The neutral state: [`Model::neutral_q`] (zero positions and angles,
    /// identity quaternions) and zero speeds.
    pub fn new(model: &'m Model) -> State<'m> {
        let mut y = model.neutral_q();
        y.resize(model.nq() + model.nu(), 0.0);
        State { model, y }
    }

    /// The state `y = (q, u)` given as a vector ([`EvalError::StateLength`] if
    /// its length is not `nq + nu`).
    pub fn from_y(model: &'m Model, y: &[f64]) -> Result<State<'m>, EvalError> {
        crate::model::check_len("y", model.nq() + model.nu(), y.len())?;
        Ok(State {
            model,
            y: y.to_vec(),
        })
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The whole state `y = (q, u)`.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// The coordinates q.
    pub fn q(&self) -> &[f64] {
        &self.y[..self.model.nq()]
    }

    /// The generalized speeds u.
    pub fn u(&self) -> &[f64] {
        &self.y[self.model.nq()..]
    }

    /// The state vector, consumed.
    pub fn into_y(self) -> Vec<f64> {
        self.y
    }

    /// The joint's offsets, after checking that it is of kind `want`.
    fn offsets(
        &self,
        joint: &impl JointRef,
        want: &'static str,
        ok: fn(&JointKind) -> bool,
    ) -> Result<JointOffsets, EvalError> {
        let id = joint.resolve(self.model)?;
        let j = self.model.joint(id)?;
        if !ok(j.kind()) || j.is_prescribed() {
            return Err(EvalError::JointKindMismatch {
                joint: j.name().to_owned(),
                expected: want,
                kind: j.kind().name(j.is_prescribed()),
            });
        }
        self.model.state_offsets(id)
    }

    fn free(&self, joint: &impl JointRef) -> Result<JointOffsets, EvalError> {
        self.offsets(joint, "free", |k| matches!(k, JointKind::Free))
    }

    fn ball(&self, joint: &impl JointRef) -> Result<JointOffsets, EvalError> {
        self.offsets(joint, "spherical", |k| matches!(k, JointKind::Spherical))
    }

    fn planar(&self, joint: &impl JointRef) -> Result<JointOffsets, EvalError> {
        self.offsets(joint, "planar", |k| matches!(k, JointKind::Planar { .. }))
    }

    fn one_dof(&self, joint: &impl JointRef) -> Result<JointOffsets, EvalError> {
        self.offsets(joint, "revolute or prismatic", |k| k.one_dof().is_some())
    }

    fn write3(&mut self, at: usize, v: &Vector3<f64>) {
        self.y[at..at + 3].copy_from_slice(v.as_slice());
    }

    fn read3(&self, at: usize) -> Vector3<f64> {
        Vector3::new(self.y[at], self.y[at + 1], self.y[at + 2])
    }

    fn write_quaternion(&mut self, at: usize, r: &UnitQuaternion<f64>) {
        self.y[at..at + 4].copy_from_slice(&[r.w, r.i, r.j, r.k]);
    }

    /// The attitude `q/|q|` of the quaternion at `at` (normalized on use,
    /// as every evaluation does).
    fn read_quaternion(&self, at: usize, joint: &str) -> Result<UnitQuaternion<f64>, EvalError> {
        let c = Quaternion::new(self.y[at], self.y[at + 1], self.y[at + 2], self.y[at + 3]);
        let n = c.norm();
        if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
            return Err(EvalError::DegenerateQuaternion {
                joint: joint.to_owned(),
                index: at,
                norm: n,
            });
        }
        Ok(UnitQuaternion::new_normalize(c))
    }

    fn name(&self, joint: &impl JointRef) -> Result<String, EvalError> {
        let id = joint.resolve(self.model)?;
        Ok(self.model.joint(id)?.name().to_owned())
    }

    /// Sets a free joint's position (m) and orientation.
    pub fn set_free_pose(
        &mut self,
        joint: impl JointRef,
        position: Vector3<f64>,
        orientation: UnitQuaternion<f64>,
    ) -> Result<&mut Self, EvalError> {
        let o = self.free(&joint)?;
        self.write3(o.y_q.start, &position);
        self.write_quaternion(o.y_q.start + 3, &orientation);
        Ok(self)
    }

    /// A free joint's position (m) and orientation (`q/|q|`).
    pub fn free_pose(
        &self,
        joint: impl JointRef,
    ) -> Result<(Vector3<f64>, UnitQuaternion<f64>), EvalError> {
        let o = self.free(&joint)?;
        let r = self.read_quaternion(o.y_q.start + 3, &self.name(&joint)?)?;
        Ok((self.read3(o.y_q.start), r))
    }

    /// Sets a free joint's velocity (m/s) and angular velocity (rad/s).
    pub fn set_free_velocity(
        &mut self,
        joint: impl JointRef,
        velocity: Vector3<f64>,
        angular_velocity: Vector3<f64>,
    ) -> Result<&mut Self, EvalError> {
        let o = self.free(&joint)?;
        self.write3(o.y_u.start, &velocity);
        self.write3(o.y_u.start + 3, &angular_velocity);
        Ok(self)
    }

    /// A free joint's velocity (m/s) and angular velocity (rad/s).
    pub fn free_velocity(
        &self,
        joint: impl JointRef,
    ) -> Result<(Vector3<f64>, Vector3<f64>), EvalError> {
        let o = self.free(&joint)?;
        Ok((self.read3(o.y_u.start), self.read3(o.y_u.start + 3)))
    }

    /// Sets a revolute joint's angle (rad) or a prismatic joint's
    /// displacement (m).
    pub fn set_coordinate(
        &mut self,
        joint: impl JointRef,
        value: f64,
    ) -> Result<&mut Self, EvalError> {
        let o = self.one_dof(&joint)?;
        self.y[o.y_q.start] = value;
        Ok(self)
    }

    /// A revolute joint's angle (rad) or a prismatic joint's displacement (m).
    pub fn coordinate(&self, joint: impl JointRef) -> Result<f64, EvalError> {
        Ok(self.y[self.one_dof(&joint)?.y_q.start])
    }

    /// Sets a revolute or prismatic joint's rate (rad/s or m/s).
    pub fn set_rate(&mut self, joint: impl JointRef, value: f64) -> Result<&mut Self, EvalError> {
        let o = self.one_dof(&joint)?;
        self.y[o.y_u.start] = value;
        Ok(self)
    }

    /// A revolute or prismatic joint's rate (rad/s or m/s).
    pub fn rate(&self, joint: impl JointRef) -> Result<f64, EvalError> {
        Ok(self.y[self.one_dof(&joint)?.y_u.start])
    }

    /// Sets a spherical joint's orientation.
    pub fn set_spherical_orientation(
        &mut self,
        joint: impl JointRef,
        orientation: UnitQuaternion<f64>,
    ) -> Result<&mut Self, EvalError> {
        let o = self.ball(&joint)?;
        self.write_quaternion(o.y_q.start, &orientation);
        Ok(self)
    }

    /// A spherical joint's orientation (`q/|q|`).
    pub fn spherical_orientation(
        &self,
        joint: impl JointRef,
    ) -> Result<UnitQuaternion<f64>, EvalError> {
        let o = self.ball(&joint)?;
        self.read_quaternion(o.y_q.start, &self.name(&joint)?)
    }

    /// Sets a spherical joint's angular velocity (rad/s).
    pub fn set_spherical_angular_velocity(
        &mut self,
        joint: impl JointRef,
        angular_velocity: Vector3<f64>,
    ) -> Result<&mut Self, EvalError> {
        let o = self.ball(&joint)?;
        self.write3(o.y_u.start, &angular_velocity);
        Ok(self)
    }

    /// A spherical joint's angular velocity (rad/s).
    pub fn spherical_angular_velocity(
        &self,
        joint: impl JointRef,
    ) -> Result<Vector3<f64>, EvalError> {
        Ok(self.read3(self.ball(&joint)?.y_u.start))
    }

    /// Sets a planar joint's position `(x, y)` along the in-plane axes
    /// (parent joint frame, m) and its angle θ about the normal (rad).
    pub fn set_planar_pose(
        &mut self,
        joint: impl JointRef,
        position: Vector2<f64>,
        angle: f64,
    ) -> Result<&mut Self, EvalError> {
        let o = self.planar(&joint)?;
        let at = o.y_q.start;
        self.y[at..at + 3].copy_from_slice(&[position.x, position.y, angle]);
        Ok(self)
    }

    /// A planar joint's position `(x, y)` (m) and angle θ (rad).
    pub fn planar_pose(&self, joint: impl JointRef) -> Result<(Vector2<f64>, f64), EvalError> {
        let at = self.planar(&joint)?.y_q.start;
        Ok((Vector2::new(self.y[at], self.y[at + 1]), self.y[at + 2]))
    }

    /// Sets a planar joint's speeds: the velocity `(v_x, v_y)` of the
    /// child-side origin along the child-side in-plane axes (m/s, not
    /// `(ẋ, ẏ)`; see [`JointKind::Planar`]) and the angular velocity about
    /// the normal (rad/s).
    pub fn set_planar_velocity(
        &mut self,
        joint: impl JointRef,
        velocity: Vector2<f64>,
        angular_velocity: f64,
    ) -> Result<&mut Self, EvalError> {
        let o = self.planar(&joint)?;
        let at = o.y_u.start;
        self.y[at..at + 3].copy_from_slice(&[velocity.x, velocity.y, angular_velocity]);
        Ok(self)
    }

    /// A planar joint's velocity `(v_x, v_y)` along the child-side in-plane
    /// axes (m/s) and angular velocity about the normal (rad/s).
    pub fn planar_velocity(&self, joint: impl JointRef) -> Result<(Vector2<f64>, f64), EvalError> {
        let at = self.planar(&joint)?.y_u.start;
        Ok((Vector2::new(self.y[at], self.y[at + 1]), self.y[at + 2]))
    }
}
