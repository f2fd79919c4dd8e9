//! Frames and their Jacobians, read from the kinematics stage's output in
//! O(depth) per frame: the frame's pose, the `6 x nu` Jacobian of its origin
//! and orientation, its velocity and its prescribed-motion part, its bias
//! acceleration (at du/dt = 0) and its prescribed-motion part.
//!
//! For a frame F fixed in body k, with origin at `p` (relative to O') and
//! orientation `R` (frame to E), every speed `u_r` that moves k has the
//! partial twist `S_r = (ω_r, v_r)` (world components, about O', the
//! kinematics pass's motion subspace columns), and the frame's columns are
//!
//! ```text
//! J_r = [ v_r + ω_r × p ]   (velocity of the frame origin)
//!       [ ω_r           ]   (angular velocity of the frame)
//! ```
//!
//! (zero for a speed that does not move k), so that, with the remainder
//! twist `(ω_t, v_t)` from the prescribed joints,
//!
//! ```text
//! [ v_F ]  =  J u  +  [ v_t + ω_t × p ]
//! [ ω_F ]             [ ω_t           ]
//! ```
//!
//! The bias acceleration is the classical acceleration of the frame origin
//! and the angular acceleration at du/dt = 0, from the pass's spatial bias
//! acceleration `a0 = (α0, a0_O)` of body k and its twist `(ω, v_O)`:
//! `a_F = a0_O + α0 × p + ω × (v_O + ω × p)`, `α_F = α0`; so that
//! `d/dt [v_F; ω_F] = J du/dt + b`, with `b = J̇ u + d/dt (prescribed part)`.
//! Rows: linear first, then angular (as Pinocchio's `Motion`); in
//! [`Components::Local`] both halves are rotated by `Rᵀ`.

use nalgebra::{DMatrix, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use nalgebra::{Vector3, Vector6};

use crate::kinematics::Kinematics;
use crate::model::view::KinematicsBuffers;
use crate::model::{Components, EvalError, FrameRef, Model, check_len};
use crate::spatial::Motion;

/// Where a frame is at the state of a kinematics pass: its body (`None`
/// for a frame on the ground), its origin relative to O' and its rotation
/// (frame to E), both in E components.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed {
    pub body: Option<usize>,
    pub origin: Vector3<f64>,
    pub rotation: Matrix3<f64>,
}

/// Places `frame` with the poses of `buf`.
pub(crate) fn place(
    model: &Model,
    buf: &KinematicsBuffers,
    frame: FrameRef,
) -> Result<Placed, EvalError> {
    let at_body = |k: usize, point: &Vector3<f64>, rot: Option<&Matrix3<f64>>| Placed {
        body: Some(k),
        origin: buf.position[k] + buf.rotation[k] * point,
        rotation: match rot {
            Some(r) => buf.rotation[k] * r,
            None => buf.rotation[k],
        },
    };
    match frame {
        FrameRef::Body(id) => Ok(at_body(model.check_body(id)?, &Vector3::zeros(), None)),
        FrameRef::Point { body, point } => {
            let k = model.check_body(body)?;
            if let Some(&value) = point.iter().find(|x| !x.is_finite()) {
                return Err(EvalError::InvalidParameter {
                    context: format!("point of body `{}`", model.bodies[k].name()),
                    name: "point",
                    value,
                    reason: "must be finite",
                });
            }
            Ok(at_body(k, &point, None))
        }
        FrameRef::Frame(id) => {
            let f = &model.frames[model.check_frame(id)?];
            let (t, r) = (
                f.placement.translation.vector,
                *f.placement.rotation.to_rotation_matrix().matrix(),
            );
            Ok(match model.carrier(f.parent)? {
                Some(k) => at_body(k, &t, Some(&r)),
                // On the ground: fixed in E, placed relative to O'.
                None => Placed {
                    body: None,
                    origin: t - buf.origin,
                    rotation: r,
                },
            })
        }
    }
}

/// `[lin; ang]` in the components asked for.
fn stack(placed: &Placed, lin: Vector3<f64>, ang: Vector3<f64>, c: Components) -> Vector6<f64> {
    let (lin, ang) = match c {
        Components::World => (lin, ang),
        Components::Local => (placed.rotation.tr_mul(&lin), placed.rotation.tr_mul(&ang)),
    };
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// The velocity of the frame origin and the angular velocity from the twist
/// `tw` of the frame's body.
fn velocity_of(placed: &Placed, tw: &Motion, c: Components) -> Vector6<f64> {
    stack(placed, tw.velocity_at(&placed.origin), tw.ang, c)
}

/// The classical acceleration of the frame origin and the angular
/// acceleration from the spatial acceleration `a` and twist `tw` of the
/// frame's body: `a_p = a_O + α × p + ω × v_p`.
fn acceleration_of(placed: &Placed, a: &Motion, tw: &Motion, c: Components) -> Vector6<f64> {
    let p = &placed.origin;
    let lin = a.velocity_at(p) + tw.ang.cross(&tw.velocity_at(p));
    stack(placed, lin, a.ang, c)
}

/// Writes the frame's `6 x nu` Jacobian into `out`: zeros, then the columns
/// of the speeds on the path from the frame's body to the root, O(depth).
pub(crate) fn write_jacobian(
    model: &Model,
    buf: &KinematicsBuffers,
    placed: &Placed,
    c: Components,
    out: &mut DMatrix<f64>,
) {
    out.fill(0.0);
    let mut next = placed.body;
    while let Some(b) = next {
        let j = &model.joints[b];
        for r in j.u_offset..j.u_offset + j.nu {
            let col = velocity_of(placed, &buf.partial_twist[r], c);
            out.fixed_view_mut::<6, 1>(0, r).copy_from(&col);
        }
        next = model.topology.parent[b];
    }
}

/// The spatial acceleration (about O') body `k` has from the prescribed
/// joints alone (u = 0, du/dt = 0), O(depth): the sum over the prescribed
/// joints on the path of `S q̈ + v_t,parent ×ᵐ (S q̇)`, the bias recursion of
/// the kinematics pass with only the prescribed twists (at u = 0 the other
/// joints' across-joint terms vanish).
fn prescribed_acceleration(model: &Model, buf: &KinematicsBuffers, k: usize) -> Motion {
    let mut a = Motion::ZERO;
    let mut next = Some(k);
    while let Some(b) = next {
        let parent = model.topology.parent[b];
        if model.joints[b].joint.is_prescribed() {
            let (s, sample) = (&buf.joint_axis[b], &buf.joint_sample[b]);
            let v_par = parent.map_or(Motion::ZERO, |p| buf.twist_remainder[p]);
            a += s.scaled(sample.acceleration) + v_par.cross_motion(&s.scaled(sample.velocity));
        }
        next = parent;
    }
    a
}

impl Kinematics<'_> {
    fn placed(&self, frame: impl Into<FrameRef>) -> Result<Placed, EvalError> {
        place(self.model, self.buf, frame.into())
    }

    /// The absolute pose of `frame` in E: `p_E = X p_frame`, with its origin
    /// (m, E components) and its orientation (frame to E). A body frame's is
    /// [`origin`](Self::origin) and [`rotation`](Self::rotation); a model
    /// frame's is the body's pose composed with the frame's placement.
    ///
    /// ```
    /// use kane::kinematics::FrameRef;
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// use nalgebra::{Isometry3, Vector3};
    /// let mut b = ModelBuilder::new();
    /// let arm = b.add_body(Body::sphere("arm", 1.0, 0.1)?, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// let tool = b.add_frame("tool", arm, Isometry3::translation(0.5, 0.0, 0.0))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let kin = model.kinematics(&mut ws, 0.0, &[std::f64::consts::FRAC_PI_2], &[0.0])?;
    /// let pose = kin.frame_pose(tool)?;
    /// assert!((pose.translation.vector - Vector3::new(0.0, 0.5, 0.0)).norm() < 1e-15);
    /// let point = kin.frame_pose(FrameRef::Point { body: arm, point: Vector3::x() })?;
    /// assert!((point.translation.vector - Vector3::y()).norm() < 1e-15);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn frame_pose(&self, frame: impl Into<FrameRef>) -> Result<Isometry3<f64>, EvalError> {
        let placed = self.placed(frame)?;
        let r = Rotation3::from_matrix_unchecked(placed.rotation);
        Ok(Isometry3::from_parts(
            Translation3::from(self.buf.origin + placed.origin),
            UnitQuaternion::from_rotation_matrix(&r),
        ))
    }

    /// Writes the `6 x nu` Jacobian of `frame` into `jacobian` (rows 0-2:
    /// velocity of the frame origin; rows 3-5: angular velocity; in
    /// `components`), so that `[v; ω] = J u + ` [`frame_prescribed_velocity`](Self::frame_prescribed_velocity):
    /// column r is `[v_r + ω_r × p; ω_r]` for the partial twist
    /// `(ω_r, v_r)` of speed r (see the equations in [`crate::kinematics`]),
    /// zero for a speed that does not move the frame's body. O(depth) after
    /// zeroing `jacobian`; allocates nothing. A frame on the ground has a zero
    /// Jacobian. Pinocchio's `computeFrameJacobian` with `LOCAL` is
    /// [`Components::Local`], with `LOCAL_WORLD_ALIGNED` [`Components::World`].
    ///
    /// Errors: [`EvalError::StateLength`] unless `jacobian` is `6 x nu`; an
    /// unknown or foreign frame or body; a non-finite body point.
    ///
    /// ```
    /// use kane::kinematics::Components;
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// use nalgebra::{DMatrix, Isometry3, Vector3};
    /// let mut b = ModelBuilder::new();
    /// let arm = b.add_body(Body::sphere("arm", 1.0, 0.1)?, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// let tool = b.add_frame("tool", arm, Isometry3::translation(0.5, 0.0, 0.0))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let kin = model.kinematics(&mut ws, 0.0, &[0.0], &[2.0])?;
    /// let mut j = DMatrix::zeros(6, model.nu());
    /// kin.frame_jacobian(tool, Components::World, &mut j)?;
    /// // The tool point moves along +y at 0.5 m/s per rad/s, about +z.
    /// assert_eq!(j.column(0).as_slice(), &[0.0, 0.5, 0.0, 0.0, 0.0, 1.0]);
    /// assert_eq!(kin.frame_velocity(tool, Components::World)?, j.column(0) * 2.0);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn frame_jacobian(
        &self,
        frame: impl Into<FrameRef>,
        components: Components,
        jacobian: &mut DMatrix<f64>,
    ) -> Result<(), EvalError> {
        check_len("frame Jacobian rows", 6, jacobian.nrows())?;
        check_len("frame Jacobian columns", self.model.nu, jacobian.ncols())?;
        let placed = self.placed(frame)?;
        write_jacobian(self.model, self.buf, &placed, components, jacobian);
        Ok(())
    }

    /// The velocity of the frame origin (m/s) and the frame's angular
    /// velocity (rad/s), linear first, in `components`: `J u + v_t`.
    pub fn frame_velocity(
        &self,
        frame: impl Into<FrameRef>,
        components: Components,
    ) -> Result<Vector6<f64>, EvalError> {
        let placed = self.placed(frame)?;
        Ok(match placed.body {
            Some(k) => velocity_of(&placed, &self.buf.twist[k], components),
            None => Vector6::zeros(),
        })
    }

    /// The velocity the frame has from the prescribed joints alone (u = 0),
    /// `v_t = [v_t + ω_t × p; ω_t]` from the remainder twist `(ω_t, v_t)`
    /// of its body (see [`crate::kinematics`]): the frame's velocity is
    /// `J u + v_t`. Zero on a model without prescribed joints.
    pub fn frame_prescribed_velocity(
        &self,
        frame: impl Into<FrameRef>,
        components: Components,
    ) -> Result<Vector6<f64>, EvalError> {
        let placed = self.placed(frame)?;
        Ok(match placed.body {
            Some(k) => velocity_of(&placed, &self.buf.twist_remainder[k], components),
            None => Vector6::zeros(),
        })
    }

    /// The bias acceleration of the frame: the classical acceleration of its
    /// origin (m/s²) and its angular acceleration (rad/s²), linear first, at
    /// the state's u with du/dt = 0, so that
    /// `d/dt [v; ω] = J du/dt + b` (in [`Components::World`]; in
    /// [`Components::Local`] the same vectors in the frame's axes). It is
    /// `J̇ u` plus the rate of the prescribed part (the prescribed joints'
    /// second derivatives and their products with the speeds); on a model
    /// without prescribed joints it is Pinocchio's
    /// `getFrameClassicalAcceleration` after `forwardKinematics(q, v, 0)`.
    /// O(1) after the kinematics pass.
    ///
    /// ```
    /// use kane::kinematics::Components;
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// use nalgebra::{Isometry3, Vector3, Vector6};
    /// let mut b = ModelBuilder::new();
    /// let arm = b.add_body(Body::sphere("arm", 1.0, 0.1)?, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// let tool = b.add_frame("tool", arm, Isometry3::translation(0.5, 0.0, 0.0))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let kin = model.kinematics(&mut ws, 0.0, &[0.0], &[2.0])?;
    /// // The centripetal acceleration ω² r towards the hinge.
    /// let b = kin.frame_bias_acceleration(tool, Components::World)?;
    /// assert!((b - Vector6::new(-2.0, 0.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-15);
    /// # Ok::<(), kane::Error>(())
    /// ```
    #[doc(alias = "frame_classical_acceleration")]
    pub fn frame_bias_acceleration(
        &self,
        frame: impl Into<FrameRef>,
        components: Components,
    ) -> Result<Vector6<f64>, EvalError> {
        let placed = self.placed(frame)?;
        Ok(match placed.body {
            Some(k) => acceleration_of(
                &placed,
                // In the computation frame, whose classical point
                // accelerations are the absolute ones.
                &self.buf.frame_bias_acceleration[k],
                &self.buf.frame_twist[k],
                components,
            ),
            None => Vector6::zeros(),
        })
    }

    /// The acceleration the frame has from the prescribed joints alone
    /// (u = 0, du/dt = 0): the classical acceleration of its origin and its
    /// angular acceleration, linear first. O(depth): the prescribed joints
    /// on the path contribute `S q̈ + v_t,parent ×ᵐ S q̇` to the spatial
    /// acceleration. Zero on a model without prescribed joints; equal to
    /// [`frame_bias_acceleration`](Self::frame_bias_acceleration) of a state
    /// with u = 0.
    pub fn frame_prescribed_acceleration(
        &self,
        frame: impl Into<FrameRef>,
        components: Components,
    ) -> Result<Vector6<f64>, EvalError> {
        let placed = self.placed(frame)?;
        Ok(match placed.body {
            Some(k) => {
                let a = prescribed_acceleration(self.model, self.buf, k);
                acceleration_of(&placed, &a, &self.buf.twist_remainder[k], components)
            }
            None => Vector6::zeros(),
        })
    }
}
