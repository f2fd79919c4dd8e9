//! Random multibody systems as plain descriptions, their proptest strategies,
//! and the translation of a description into a [`Model`] and an initial state.
//!
//! A [`SystemSpec`] is a free-floating root plus up to seven links, each with
//! a parent among the bodies before it (so the description is always a valid
//! tree), a joint kind, axis, placements, mass properties and, for 1-DOF
//! joints, a drive (free coordinate with its initial value and rate, or a
//! prescribed smooth motion). Proptest shrinks the description: links are
//! dropped, parents fall back to the root, rotation vectors to zero
//! (identity), axes to `z`, polynomials and sinusoid lists to empty, so a
//! counterexample ends up as a few bodies with round numbers.
//!
//! Degeneracy is kept out by construction (see [`Shape`]): masses are in
//! [0.2, 5] kg, solid bodies have every principal moment at least
//! `0.002 m` kg m² (flat plates included), and the only singular tensors
//! (slender rods, zero inertia about their own axis) never sit where that
//! zero direction could be a joint motion: a rod on a revolute joint is
//! laid perpendicular to the hinge axis, a rod on a spherical joint or on
//! the free root is given a thin radius (5 % of its length, a solid
//! cylinder). The mass matrix is then positive
//! definite, with condition numbers up to about 2e5 (measured over 20 000
//! random states).

use std::sync::Arc;

use kane::motion::{Polynomial, PrescribedMotion, Sinusoid, Sum};
use kane::{Body, BodyId, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Three numbers, printed on one line even by `{:#?}` (so that shrunk
/// counterexamples stay readable), with every digit (so that they can be
/// pasted back).
#[derive(Clone, Copy, PartialEq)]
pub struct V3(pub [f64; 3]);

impl std::fmt::Debug for V3 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "[{x:?}, {y:?}, {z:?}]")
    }
}

/// A rigid placement: translation (m) and rotation vector (axis × angle, rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub translation: V3,
    pub rotation: V3,
}

impl Pose {
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(v3(self.translation)),
            rotvec(self.rotation),
        )
    }
}

/// Mass distribution of a body.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A general body: central inertia `R diag(Syy+Szz, Sxx+Szz, Sxx+Syy) Rᵀ`
    /// from the second moments of the mass distribution along its principal
    /// axes, `S = mass * second_moments` (m²; each >= 0, so the tensor is
    /// physical: positive and satisfying the triangle inequality), principal
    /// axes rotated by the rotation vector `principal_axes`.
    Solid {
        second_moments: V3,
        principal_axes: V3,
    },
    /// A slender rod of `length` along `direction` (body frame; for a rod
    /// on a revolute joint the direction is taken perpendicular to the
    /// hinge): zero inertia about its own axis.
    Rod { length: f64, direction: V3 },
}

/// Mass properties: mass (kg), centre of mass (body frame, m), shape.
#[derive(Clone, Debug, PartialEq)]
pub struct MassSpec {
    pub mass: f64,
    pub com: V3,
    pub shape: Shape,
}

/// One sinusoid `amplitude sin(angular_frequency t + phase)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wave {
    pub amplitude: f64,
    pub angular_frequency: f64,
    pub phase: f64,
}

/// A prescribed coordinate: polynomial (lowest degree first) plus sinusoids.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSpec {
    pub polynomial: Vec<f64>,
    pub waves: Vec<Wave>,
}

/// Drive of a 1-DOF joint.
#[derive(Clone, Debug, PartialEq)]
pub enum Drive {
    /// A generalized coordinate with initial value `q` and rate `u`.
    Free { q: f64, u: f64 },
    /// A prescribed function of time.
    Prescribed(MotionSpec),
}

/// A link's joint, with its initial state.
#[derive(Clone, Debug, PartialEq)]
pub enum JointSpec {
    Revolute {
        axis: V3,
        drive: Drive,
    },
    Prismatic {
        axis: V3,
        drive: Drive,
    },
    /// Initial relative attitude (rotation vector) and relative angular
    /// velocity (child-side joint-frame components).
    Spherical {
        attitude: V3,
        angular_velocity: V3,
    },
    Fixed,
}

/// A body hanging from an earlier one.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSpec {
    /// Raw parent choice; the parent of body `k` (k >= 1) is `parent % k`,
    /// so 0 (the root) is what shrinking reaches.
    pub parent: usize,
    pub joint: JointSpec,
    pub parent_placement: Pose,
    pub child_placement: Pose,
    pub body: MassSpec,
}

/// The free-floating root (free joint to the ground, identity placements)
/// and its initial state: position, attitude (rotation vector), velocity
/// (inertial components), angular velocity (body components).
#[derive(Clone, Debug, PartialEq)]
pub struct RootSpec {
    pub body: MassSpec,
    pub position: V3,
    pub attitude: V3,
    pub velocity: V3,
    pub angular_velocity: V3,
}

/// A whole system: body 0 is the root, body k is `links[k - 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    pub root: RootSpec,
    pub links: Vec<LinkSpec>,
}

impl SystemSpec {
    /// Parent index of body `k >= 1`.
    pub fn parent_of(&self, k: usize) -> usize {
        self.links[k - 1].parent % k
    }

    pub fn num_bodies(&self) -> usize {
        1 + self.links.len()
    }

    pub fn has_prescribed(&self) -> bool {
        self.links.iter().any(|l| {
            matches!(
                l.joint,
                JointSpec::Revolute {
                    drive: Drive::Prescribed(_),
                    ..
                } | JointSpec::Prismatic {
                    drive: Drive::Prescribed(_),
                    ..
                }
            )
        })
    }

    pub fn has_fixed(&self) -> bool {
        self.links.iter().any(|l| l.joint == JointSpec::Fixed)
    }
}

#[path = "spec_build.rs"]
mod build;
#[path = "spec_strategies.rs"]
mod strategies;

pub use build::*;
pub use strategies::*;
