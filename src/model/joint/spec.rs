//! The joint description: its kind, placements and drive, and the ids that
//! name bodies and their joints.

use std::fmt;
use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use super::JointKind;
use crate::motion::PrescribedMotion;

/// A body of one [`Model`](crate::Model): its index, tagged with the model
/// it belongs to. Each body has exactly one joint (to its parent or to the
/// ground), so a `BodyId` names that joint too.
///
/// The ids a [`ModelBuilder`](crate::ModelBuilder) returns are valid in the
/// model it builds and in every clone of that model (clones are the same
/// system). Given to another model, an id is refused with
/// [`EvalError::ForeignBody`](crate::EvalError::ForeignBody) instead of naming
/// whatever body has the same index there; look bodies up by name with
/// [`Model::body_id`](crate::Model::body_id) or
/// [`Model::joint_id`](crate::Model::joint_id) to carry them across models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId {
    pub(crate) index: usize,
    /// The tag of the builder, and so of the model, that issued the id.
    pub(crate) model: u64,
}

impl BodyId {
    /// The body's index, in the order bodies were added (0-based).
    pub fn index(self) -> usize {
        self.index
    }
}

/// What a joint connects the child to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parent {
    /// The inertial frame E.
    Ground,
    /// A body added earlier.
    Body(BodyId),
}

impl From<BodyId> for Parent {
    fn from(b: BodyId) -> Parent {
        Parent::Body(b)
    }
}

/// How a 1-DOF joint coordinate evolves.
#[derive(Clone)]
pub enum Drive {
    /// A generalized coordinate, with a generalized speed, governed by the
    /// equations of motion.
    Free,
    /// A function of time; the coordinate adds no generalized speed.
    Prescribed(Arc<dyn PrescribedMotion>),
}

impl fmt::Debug for Drive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Drive::Free => f.write_str("Free"),
            Drive::Prescribed(m) => f.debug_tuple("Prescribed").field(m).finish(),
        }
    }
}

/// A joint description: its kind, where it sits in the parent, where the
/// child sits on it, and its drive.
///
/// The child's pose in the parent frame is
/// `X_parent_child(q) = parent_placement · X_joint(q) · child_placement`,
/// where `X_joint(q)` is the joint's own motion (a rotation about or a
/// translation along the axis, or a free pose).
///
/// ```
/// use kane::{Joint, motion::Sinusoid};
/// use nalgebra::{Isometry3, Vector3};
/// // A hinge 0.5 m along the parent's x axis, about its y axis, whose
/// // angle is prescribed as 0.35 sin(1.5 t).
/// let hinge = Joint::revolute("hinge", Vector3::y())
///     .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0))
///     .prescribed(Sinusoid::new(0.35, 1.5));
/// assert_eq!(hinge.name(), "hinge");
/// ```
#[derive(Debug, Clone)]
pub struct Joint {
    pub(crate) name: String,
    pub(crate) kind: JointKind,
    pub(crate) parent_placement: Isometry3<f64>,
    pub(crate) child_placement: Isometry3<f64>,
    pub(crate) drive: Drive,
}

impl Joint {
    fn with_kind(name: impl Into<String>, kind: JointKind) -> Joint {
        Joint {
            name: name.into(),
            kind,
            parent_placement: Isometry3::identity(),
            child_placement: Isometry3::identity(),
            drive: Drive::Free,
        }
    }

    /// A free (6-DOF) joint.
    pub fn free(name: impl Into<String>) -> Joint {
        Joint::with_kind(name, JointKind::Free)
    }

    /// A revolute joint about `axis` (joint-frame components).
    pub fn revolute(name: impl Into<String>, axis: Vector3<f64>) -> Joint {
        Joint::with_kind(name, JointKind::Revolute { axis })
    }

    /// A prismatic joint along `axis` (joint-frame components).
    pub fn prismatic(name: impl Into<String>, axis: Vector3<f64>) -> Joint {
        Joint::with_kind(name, JointKind::Prismatic { axis })
    }

    /// A spherical (ball) joint at the joint-frame origin.
    pub fn spherical(name: impl Into<String>) -> Joint {
        Joint::with_kind(name, JointKind::Spherical)
    }

    /// A fixed joint (weld).
    pub fn fixed(name: impl Into<String>) -> Joint {
        Joint::with_kind(name, JointKind::Fixed)
    }

    /// A planar joint (URDF's `planar`): translation in the plane through
    /// the joint-frame origin normal to `normal_axis` (joint-frame
    /// components), and rotation about it. Coordinates `q = (x, y, θ)`,
    /// speeds `u = (v_x, v_y, ω)` in the child-side in-plane axes, as
    /// Pinocchio's `JointModelPlanar`; [`JointKind::Planar`] states the
    /// frames.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent};
    /// use nalgebra::Vector3;
    /// let mut b = ModelBuilder::new();
    /// let puck = Body::solid_cylinder("puck", 0.2, 0.05, 0.02, Vector3::z())?;
    /// let id = b.add_body(puck, Parent::Ground, Joint::planar("table", Vector3::z()))?;
    /// let model = b.build()?;
    /// assert_eq!((model.nq(), model.nu()), (3, 3));
    /// assert_eq!(model.speed_name(2)?, "table/wz");
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn planar(name: impl Into<String>, normal_axis: Vector3<f64>) -> Joint {
        Joint::with_kind(
            name,
            JointKind::Planar {
                normal: normal_axis,
            },
        )
    }

    /// Places the joint frame in the parent's frame (default: identity).
    pub fn with_parent_placement(mut self, placement: Isometry3<f64>) -> Joint {
        self.parent_placement = placement;
        self
    }

    /// Places the child's body frame in the (child-side) joint frame
    /// (default: identity).
    pub fn with_child_placement(mut self, placement: Isometry3<f64>) -> Joint {
        self.child_placement = placement;
        self
    }

    /// Prescribes the joint coordinate as a function of time. Only the
    /// 1-DOF joints (revolute and prismatic) can be prescribed; the model builder reports
    /// [`BuildError::PrescribedMultiDof`](crate::BuildError::PrescribedMultiDof)
    /// otherwise.
    pub fn prescribed(self, motion: impl PrescribedMotion + 'static) -> Joint {
        self.with_drive(Drive::Prescribed(Arc::new(motion)))
    }

    /// Sets the drive explicitly.
    pub fn with_drive(mut self, drive: Drive) -> Joint {
        self.drive = drive;
        self
    }

    /// The joint's name (used in errors and speed names).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The joint's kind (axes normalized once the joint is in a model).
    pub fn kind(&self) -> &JointKind {
        &self.kind
    }

    /// The joint frame's placement in the parent frame.
    pub fn parent_placement(&self) -> &Isometry3<f64> {
        &self.parent_placement
    }

    /// The child frame's placement in the child-side joint frame.
    pub fn child_placement(&self) -> &Isometry3<f64> {
        &self.child_placement
    }

    /// The joint's drive.
    pub fn drive(&self) -> &Drive {
        &self.drive
    }

    /// True if the joint's coordinate is prescribed.
    pub fn is_prescribed(&self) -> bool {
        matches!(self.drive, Drive::Prescribed(_))
    }

    /// Entries of q this joint contributes (0 when prescribed).
    pub fn nq(&self) -> usize {
        if self.is_prescribed() {
            0
        } else {
            self.kind.nq()
        }
    }

    /// Generalized speeds this joint contributes (0 when prescribed).
    pub fn nu(&self) -> usize {
        if self.is_prescribed() {
            0
        } else {
            self.kind.nu()
        }
    }

    /// Short names of the joint's coordinates and speeds, for labels.
    pub(crate) fn speed_labels(&self) -> &'static [&'static str] {
        if self.is_prescribed() {
            return &[];
        }
        self.kind.speed_labels()
    }
}
