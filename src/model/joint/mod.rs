//! Joints: how a child body moves relative to its parent, and everything a
//! joint kind knows, in one room (as Pinocchio's `JointModel::calc` and
//! `joint-configuration.hxx`, Drake's `Mobilizer`).
//!
//! Each kind has a file with its motion subspace, its relative twist and
//! across-joint bias (the terms of the kinematics pass), and its
//! configuration-space operations (neutral coordinates, quaternion
//! normalization, the kinematic equations `dq/dt = f(q, u)`, the retraction
//! `q ⊕ δu` of the constraint assembly and its chart rates for the
//! linearization, labels); the `match` over [`JointKind`] that calls them
//! is here, one per operation, with no trait object and no allocation. A new
//! kind is one file and one line in each `match`.
//!
//! # The equations of each kind
//!
//! The child's pose in the parent frame is
//! `X_parent_child(q) = parent_placement · X_joint(q) · child_placement`.
//! In the kinematics pass, `R_j` and `p_j` are the joint frame's orientation
//! and origin, `R_jc` and `p_jc` the child-side joint frame's (the joint frame
//! moved by `X_joint(q)`); a motion subspace column `S_r` (the partial twist of
//! speed r) is a twist `(ω, v_O)` in world components about the pass's
//! origin O'. `(0, d)` is a translation along `d`, `(a, p × a)` a rotation
//! about the line through `p` along `a`. The relative twist is `Σ_r S_r u_r`;
//! the bias acceleration of body k is
//! `a_k = a_parent + v_parent ×ᵐ (S u) + c_J` with the across-joint bias
//! `c_J = Ṡ u − v_parent ×ᵐ (S u)`:
//!
//! | kind | q | u | `X_joint(q)` | `S` | `dq/dt` | `c_J` |
//! |---|---|---|---|---|---|---|
//! | `Revolute` | θ | θ̇ | `(Rot(a, θ), 0)` | `(R_j a, p_j × R_j a)` | `θ̇` | 0 |
//! | `Prismatic` | d | ḋ | `(1, d a)` | `(0, R_j a)` | `ḋ` | 0 |
//! | `Spherical` | quaternion `Q` | ω (child-side) | `(R(Q), 0)` | `(R_jc e_i, p_jc × R_jc e_i)` | `½ Q ⊗ (0, ω)` | 0 |
//! | `Free` | `p`, quaternion `Q` | `v = dp/dt` (parent side), ω (child-side) | `(R(Q), p)` | `(0, R_j e_i)`, `(R_jc e_i, p_jc × R_jc e_i)` | `v`, `½ Q ⊗ (0, ω)` | `v_t ×ᵐ v_r` |
//! | `Planar` | `(x, y, θ)` | `(v_x, v_y, ω)` (child-side in-plane axes) | `(Rot(n, θ), x e₁ + y e₂)` | `(0, R_jc e₁)`, `(0, R_jc e₂)`, `(R_j n, p_jc × R_j n)` | `R₂(θ) (v_x, v_y)`, `ω` | 0 |
//! | `Fixed` | none | none | `(1, 0)` | none | none | none |
//!
//! (`e_i` the coordinate axes, `R₂(θ)` the 2×2 rotation by θ, `v_t` and
//! `v_r` the free joint's translation and rotation parts of `S u`.) A
//! prescribed 1-DOF joint has no speed: its twist is `S q̇(t)` and its bias
//! `c_J = S q̈(t)`. Where a column is fixed in the parent (revolute,
//! prismatic) or in the child (spherical, planar) its rate is
//! `v_parent ×ᵐ S` or `v_child ×ᵐ S`, and `v_child ×ᵐ (S u) = v_parent ×ᵐ (S u)`:
//! `c_J` is zero. The free joint mixes both (translations fixed in the parent,
//! rotations in the child), hence `v_t ×ᵐ v_r`.

mod data;
mod fixed;
mod free;
mod planar;
mod prismatic;
pub(crate) mod quaternion;
mod revolute;
mod spec;
mod spherical;

use nalgebra::{Matrix3, Vector3};

pub(crate) use data::JointData;
pub use planar::plane_axes;
pub use spec::{BodyId, Drive, Joint, Parent};

use crate::motion::MotionSample;
use crate::spatial::Motion;

/// The kinds of joint and their coordinates (the module docs give each
/// kind's equations).
///
/// | kind | q (coordinates) | u (generalized speeds) |
/// |---|---|---|
/// | `Free` | position of the child-side joint origin (3, parent joint-frame components), quaternion (w, x, y, z) | velocity of the child-side joint origin relative to the parent (3, parent joint-frame components), angular velocity relative to the parent (3, child-side joint-frame components) |
/// | `Revolute` | angle, rad | angle rate, rad/s |
/// | `Prismatic` | displacement, m | its rate, m/s |
/// | `Spherical` | quaternion (w, x, y, z) | relative angular velocity, child-side joint-frame components |
/// | `Planar` | `(x, y, θ)`: position of the child-side joint origin along the in-plane axes `e₁`, `e₂` (m), angle about the normal (rad) | `(v_x, v_y, ω)`: velocity of the child-side joint origin relative to the parent along the child-side in-plane axes (`e₁`, `e₂` turned by θ), m/s; angular velocity about the normal, rad/s |
/// | `Fixed` | none | none |
///
/// With the default (identity) placements the parent joint frame is the
/// parent's frame and the child-side joint frame is the child's body frame, so
/// a free joint to the ground has exactly the speeds of a free-floating base:
/// the velocity of the body origin in inertial components and the angular
/// velocity in body components.
///
/// The planar joint follows Pinocchio's `JointModelPlanar` (for the normal
/// z, in-plane axes x and y): the same x, y, the angle
/// θ = atan2(sin θ, cos θ) of Pinocchio's `(cos θ, sin θ)`, and speeds equal
/// to Pinocchio's joint velocity, which is expressed in the child-side
/// frame. Unlike the free joint's, its translation speeds are therefore not
/// the rates of its coordinates: `(ẋ, ẏ) = R₂(θ) (v_x, v_y)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum JointKind {
    /// Six degrees of freedom (a floating base).
    Free,
    /// Rotation about `axis` (joint-frame components; normalized when the
    /// model is built).
    Revolute {
        /// Rotation axis.
        axis: Vector3<f64>,
    },
    /// Translation along `axis` (joint-frame components; normalized when the
    /// model is built).
    Prismatic {
        /// Translation axis.
        axis: Vector3<f64>,
    },
    /// Three rotational degrees of freedom about the joint origin.
    Spherical,
    /// A weld: the child moves with the parent.
    Fixed,
    /// Three degrees of freedom in a plane (URDF's `planar`): translation
    /// along the in-plane axes `e₁`, `e₂` ([`plane_axes`] of the normal) and
    /// rotation about `normal` through the joint origin.
    Planar {
        /// The plane's normal, the rotation axis (joint-frame components;
        /// normalized when the model is built).
        normal: Vector3<f64>,
    },
}

/// The rotation a joint speed must move inertia about (the build-time check
/// of `joint_inertia`).
pub(crate) enum InertiaTest {
    /// No rotation, or translations only.
    None,
    /// Every axis through the mass centre (free joint).
    Central,
    /// Every axis through the joint origin (spherical joint).
    AboutOrigin,
    /// The joint's axis through the joint origin (revolute joint).
    AxisAboutOrigin,
    /// The joint's axis through the mass centre (planar joint: the
    /// translations already span every in-plane motion of it).
    AxisCentral,
}

/// The single axis of a 1-DOF kind, joint-frame components.
pub(crate) enum OneDof {
    /// A rotation about the axis through the joint origin.
    Rotation(Vector3<f64>),
    /// A translation along the axis.
    Translation(Vector3<f64>),
}

impl JointKind {
    /// Number of entries of q the kind uses when its coordinate is free.
    pub fn nq(&self) -> usize {
        match self {
            JointKind::Free => free::NQ,
            JointKind::Revolute { .. } => revolute::NQ,
            JointKind::Prismatic { .. } => prismatic::NQ,
            JointKind::Spherical => spherical::NQ,
            JointKind::Fixed => fixed::NQ,
            JointKind::Planar { .. } => planar::NQ,
        }
    }

    /// Number of generalized speeds the kind adds when its coordinate is free.
    pub fn nu(&self) -> usize {
        self.speed_labels().len()
    }

    /// Short names of the kind's speeds, for labels.
    pub(crate) fn speed_labels(&self) -> &'static [&'static str] {
        match self {
            JointKind::Free => free::SPEED_LABELS,
            JointKind::Revolute { .. } => revolute::SPEED_LABELS,
            JointKind::Prismatic { .. } => prismatic::SPEED_LABELS,
            JointKind::Spherical => spherical::SPEED_LABELS,
            JointKind::Fixed => fixed::SPEED_LABELS,
            JointKind::Planar { .. } => planar::SPEED_LABELS,
        }
    }

    /// The kind's name, for errors (`prescribed` for a prescribed joint).
    pub(crate) fn name(&self, prescribed: bool) -> &'static str {
        match (self, prescribed) {
            (JointKind::Revolute { .. }, true) => "prescribed revolute",
            (JointKind::Prismatic { .. }, true) => "prescribed prismatic",
            (JointKind::Free, _) => "free",
            (JointKind::Revolute { .. }, _) => "revolute",
            (JointKind::Prismatic { .. }, _) => "prismatic",
            (JointKind::Spherical, _) => "spherical",
            (JointKind::Fixed, _) => "fixed",
            (JointKind::Planar { .. }, _) => "planar",
        }
    }

    /// Where a unit quaternion starts in the kind's coordinates, if it has one.
    pub(crate) fn quaternion_at(&self) -> Option<usize> {
        match self {
            JointKind::Free => Some(free::QUATERNION_AT),
            JointKind::Spherical => Some(spherical::QUATERNION_AT),
            _ => None,
        }
    }

    /// The kind's axis (or normal), to be normalized when the model is built.
    pub(crate) fn axis_mut(&mut self) -> Option<&mut Vector3<f64>> {
        match self {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => Some(axis),
            JointKind::Planar { normal } => Some(normal),
            _ => None,
        }
    }

    /// The in-plane axes of a planar joint with the unit normal `axis`.
    pub(crate) fn plane_axes(&self, axis: &Vector3<f64>) -> [Vector3<f64>; 2] {
        match self {
            JointKind::Planar { .. } => planar::plane_axes(axis),
            _ => [Vector3::zeros(); 2],
        }
    }

    /// The axis of a 1-DOF kind (revolute, prismatic), joint-frame
    /// components; `None` for the others.
    pub(crate) fn one_dof(&self) -> Option<OneDof> {
        match *self {
            JointKind::Revolute { axis } => Some(OneDof::Rotation(axis)),
            JointKind::Prismatic { axis } => Some(OneDof::Translation(axis)),
            _ => None,
        }
    }

    /// What the kind's speeds rotate (see [`InertiaTest`]).
    pub(crate) fn inertia_test(&self) -> InertiaTest {
        match *self {
            JointKind::Free => InertiaTest::Central,
            JointKind::Spherical => InertiaTest::AboutOrigin,
            JointKind::Revolute { .. } => InertiaTest::AxisAboutOrigin,
            JointKind::Planar { .. } => InertiaTest::AxisCentral,
            JointKind::Prismatic { .. } | JointKind::Fixed => InertiaTest::None,
        }
    }
}

/// The joint frame and the child-side joint frame in the kinematics pass:
/// orientations (world components) and origins (relative to O').
pub(crate) struct Frames {
    pub r_j: Matrix3<f64>,
    pub r_jc: Matrix3<f64>,
    pub p_j: Vector3<f64>,
    pub p_jc: Vector3<f64>,
}

/// The terms of a 1-DOF joint with the column `s`: the relative twist
/// `s q̇`, and either the partial twist `s` (a free coordinate: written into
/// the model's `partial_twist` at the joint's speed) or the bias `s q̈(t)`
/// (a prescribed one, no speed).
#[inline]
fn one_dof_motion(
    j: &JointData,
    s: Motion,
    sample: &MotionSample,
    partial_twist: &mut [Motion],
    axis: &mut Motion,
) -> (Motion, Motion) {
    *axis = s;
    let v_rel = s.scaled(sample.velocity);
    if j.nu == 1 {
        partial_twist[j.u_offset] = s;
        (v_rel, Motion::ZERO)
    } else {
        (v_rel, s.scaled(sample.acceleration))
    }
}

impl JointData {
    /// The child-side joint frame's orientation and the joint's displacement
    /// of its origin (world components) for the joint frame's orientation
    /// `r_j`; `q` the model's (normalized) coordinates, `sample` the 1-DOF
    /// coordinate (free or prescribed).
    #[inline(always)]
    pub(crate) fn place(
        &self,
        r_j: &Matrix3<f64>,
        q: &[f64],
        sample: &MotionSample,
    ) -> (Matrix3<f64>, Vector3<f64>) {
        // Slices only for the kinds that read them: the 1-DOF kinds (most
        // joints) take their coordinate from `sample`.
        let q = || &q[self.q_offset..self.q_offset + self.nq];
        match self.joint.kind {
            JointKind::Revolute { .. } => revolute::place(self, r_j, sample),
            JointKind::Prismatic { .. } => prismatic::place(self, r_j, sample),
            // On the ground with an unrotated joint frame, r_j is the
            // identity: no product with it.
            JointKind::Free if self.parent.is_none() && self.parent_rotation_is_identity => {
                free::place_in_ground(q())
            }
            JointKind::Free => free::place(r_j, q()),
            JointKind::Spherical => spherical::place(r_j, q()),
            JointKind::Fixed => fixed::place(r_j),
            JointKind::Planar { .. } => planar::place(self, r_j, q()),
        }
    }

    /// Writes the joint's partial twists (its columns of S) into
    /// `partial_twist` (all speeds; the 1-DOF column also into `axis`) and
    /// returns the relative twist `S u` and the across-joint bias `c_J`.
    #[inline(always)]
    pub(crate) fn motion(
        &self,
        f: &Frames,
        u: &[f64],
        sample: &MotionSample,
        partial_twist: &mut [Motion],
        axis: &mut Motion,
    ) -> (Motion, Motion) {
        let speeds = self.u_offset..self.u_offset + self.nu;
        let u = || &u[speeds.clone()];
        match self.joint.kind {
            JointKind::Revolute { .. } => revolute::motion(self, f, sample, partial_twist, axis),
            JointKind::Prismatic { .. } => prismatic::motion(self, f, sample, partial_twist, axis),
            JointKind::Free => free::motion(f, u(), &mut partial_twist[speeds.clone()]),
            JointKind::Spherical => spherical::motion(f, u(), &mut partial_twist[speeds.clone()]),
            JointKind::Fixed => (Motion::ZERO, Motion::ZERO),
            JointKind::Planar { .. } => {
                planar::motion(self, f, u(), &mut partial_twist[speeds.clone()])
            }
        }
    }

    /// [`motion`](Self::motion) of a free joint (`self` must be one; its
    /// speeds are `u[..6]`, body 0's) in its two parts: writes the partial
    /// twists and returns the translation `v_t = Σ S_i u_i` and the rotation
    /// `v_r = Σ S_{3+i} u_{3+i}` of `S u`. The kinematics pass forms from them
    /// both the twist (`v_t + v_r`, bias `v_t ×ᵐ v_r`) and the twist seen from
    /// the computation frame (`v_r`, bias zero) in one evaluation.
    #[inline(always)]
    pub(crate) fn free_root_motion(
        &self,
        f: &Frames,
        u: &[f64],
        partial_twist: &mut [Motion],
    ) -> (Motion, Motion) {
        debug_assert!(matches!(self.joint.kind, JointKind::Free) && self.u_offset == 0);
        free::motion_parts(f, &u[..6], &mut partial_twist[..6])
    }

    /// Writes the joint's neutral coordinates into the model's `q`: zero
    /// positions and angles, identity quaternions.
    pub(crate) fn neutral(&self, q: &mut [f64]) {
        let q = &mut q[self.q_offset..self.q_offset + self.nq];
        match self.joint.kind {
            JointKind::Free => free::neutral(q),
            JointKind::Spherical => spherical::neutral(q),
            _ => q.iter_mut().for_each(|x| *x = 0.0),
        }
    }

    /// The joint's `dq/dt = f(q, u)` into the model's `qdot`.
    #[inline]
    pub(crate) fn kinematic_equations(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) {
        let (qs, us) = (
            self.q_offset..self.q_offset + self.nq,
            self.u_offset..self.u_offset + self.nu,
        );
        let (q, u, qdot) = (&q[qs.clone()], &u[us], &mut qdot[qs]);
        match self.joint.kind {
            JointKind::Free => free::kinematic_equations(q, u, qdot),
            JointKind::Spherical => spherical::kinematic_equations(q, u, qdot),
            JointKind::Planar { .. } => planar::kinematic_equations(q, u, qdot),
            // 1-DOF (free coordinate) or nothing: dq/dt = u.
            _ => qdot.copy_from_slice(u),
        }
    }

    /// `q ← q ⊕ δu` on the joint's coordinates: the motion at the constant
    /// speeds `du` for a unit time.
    pub(crate) fn retract(&self, q: &mut [f64], du: &[f64]) {
        let q = &mut q[self.q_offset..self.q_offset + self.nq];
        let du = &du[self.u_offset..self.u_offset + self.nu];
        match self.joint.kind {
            JointKind::Free => free::retract(q, du),
            JointKind::Spherical => spherical::retract(q, du),
            JointKind::Planar { .. } => planar::retract(q, du),
            _ => q.iter_mut().zip(du).for_each(|(x, d)| *x += d),
        }
    }

    /// `dξ/dt` on the joint's speeds for the chart `q = q0 ⊕ ξ` of
    /// [`retract`](Self::retract), at `ξ` with the speeds `u`.
    pub(crate) fn chart_rates(&self, xi: &[f64], u: &[f64], out: &mut [f64]) {
        let us = self.u_offset..self.u_offset + self.nu;
        let (xi, u, out) = (&xi[us.clone()], &u[us.clone()], &mut out[us]);
        match self.joint.kind {
            JointKind::Free => free::chart_rates(xi, u, out),
            JointKind::Spherical => spherical::chart_rates(xi, u, out),
            JointKind::Planar { .. } => planar::chart_rates(xi, u, out),
            _ => out.copy_from_slice(u),
        }
    }
}
