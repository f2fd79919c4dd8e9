//! URDF import: a robot description file as a [`Model`](crate::Model).
//!
//! ```
//! use kane::urdf::{self, UrdfOptions};
//! let text = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="bob">
//!     <inertial><origin xyz="0 0 -1"/><mass value="2"/>
//!       <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
//!   </link>
//!   <joint name="hinge" type="continuous">
//!     <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let robot = urdf::load_str(text, &UrdfOptions::fixed_base())?;
//! let model = robot.build()?;
//! let hinge = model.joint_id("hinge").unwrap();
//! assert_eq!((model.q_range(hinge)?, model.u_range(hinge)?), (0..1, 0..1));
//! # Ok::<(), kane::Error>(())
//! ```
//!
//! # What is read, and how
//!
//! - **Links** become bodies. A link's `<inertial>` gives its mass, the
//!   centre of mass (the inertial `origin` xyz) and the inertia tensor in the
//!   inertial frame (rotated by the inertial `origin` rpy), all converted to
//!   the link frame.
//! - **Joints**: `revolute` and `continuous` become [`Joint::revolute`],
//!   `prismatic` becomes [`Joint::prismatic`], about or along the URDF
//!   `axis` (joint-frame components, normalized). The joint `origin` (xyz,
//!   then rpy as fixed-axis roll, pitch, yaw: `R = Rz(yaw) Ry(pitch)
//!   Rx(roll)`) places the joint frame in the parent link frame; the child
//!   link frame is the joint frame moved by the joint coordinate, as in the
//!   URDF specification. The coordinate is the URDF joint value (rad or m), so
//!   `q = 0` is the URDF zero configuration.
//! - **Fixed joints** weld the child link to its parent: the child is merged
//!   into the body of its parent (composite mass, centre of mass and inertia,
//!   exactly as [`Body::merged_with`]), and is not a body of its own.
//!   [`UrdfRobot::link_frame`] tells on which body (or the ground) every link
//!   sits and where. Each body is named after the first link of its welded
//!   group (the one on the moving joint, or the root).
//! - **Massless links** (no `<inertial>`, or mass and inertia all zero) are
//!   frames: welded to a massive link they add nothing; the root of a fixed
//!   base may be massless. A massless group of welded links on a moving joint
//!   (or the root of a floating base) cannot be a rigid body of positive
//!   mass and is refused with [`UrdfError::MasslessLink`] naming the link: a
//!   zero mass there makes the mass matrix singular (Pinocchio then fails as
//!   well), and an invented small mass would be a silent change of the robot.
//! - **The base**: with [`UrdfOptions::fixed_base`] the root link and the
//!   links welded to it are the ground (frame E, coinciding with the root
//!   link frame); their mass does not enter the dynamics and they are not
//!   bodies. With [`UrdfOptions::floating_base`] the root link's body is on a
//!   [`Joint::free`] named [`ROOT_JOINT`] to the ground: `q` starts with the
//!   position of the root link frame origin (E components, m) and its
//!   orientation quaternion (w, x, y, z), `u` with that origin's velocity (E
//!   components) and the angular velocity (root link frame components).
//! - **Order**: bodies are added depth first from the root, children in the
//!   order their joints appear in the file. Find a joint's coordinates by
//!   name: [`Model::joint_id`](crate::Model::joint_id) then
//!   [`Model::q_range`](crate::Model::q_range) and
//!   [`Model::u_range`](crate::Model::u_range) (or [`UrdfRobot::q_range`],
//!   [`UrdfRobot::u_range`] before building).
//! - **Prescribed motion**: [`UrdfRobot::prescribe`] makes any revolute,
//!   continuous or prismatic joint follow a function of time before the model
//!   is built; [`UrdfRobot::into_builder`] hands over a [`ModelBuilder`](crate::ModelBuilder) for
//!   force elements (gravity: [`UniformGravity`](crate::UniformGravity)) and
//!   further bodies.
//!
//! # What is refused, and what is ignored
//!
//! Refused with a [`UrdfError`] naming the element: `planar`, `floating` and
//! (non-standard) `spherical` joints; `<mimic>` (unless
//! [`MimicJoints::Independent`]); a link that is the child of two joints, a
//! closed loop of joints, several root links; a joint naming an undefined
//! link; non-zero `<dynamics damping friction>` (unless
//! [`JointDynamics::Ignore`] or [`JointDynamics::ViscousDamping`]); a
//! non-finite number; a negative mass ([`BuildError::InvalidMass`](crate::BuildError::InvalidMass) inside [`Error::Build`] naming the
//! link). Inertia tensors are checked (positive semi-definite, triangle
//! inequality) on the bodies kane simulates, the composites of welded
//! groups, by [`Body::new`] ([`BuildError::InvalidInertia`](crate::BuildError::InvalidInertia) naming the group's
//! first link): only the composite enters the equations of motion, and
//! published robots weld links whose own tensors are not physical (ANYmal
//! C's camera and hatch links) into bodies that are.
//!
//! Visual geometry does not enter the equations of motion but is kept for
//! drawing: [`UrdfRobot::visual_model`] turns each link's `<visual>` boxes,
//! cylinders and spheres (with their origins and material colours) into a
//! [`VisualModel`](crate::visual::VisualModel) of the built model. Meshes and
//! capsules are skipped and listed by [`UrdfRobot::skipped_visuals`]; so
//! are visuals of links welded to a fixed base (the ground has no visuals).
//!
//! Ignored, because they do not enter the rigid-body equations of motion:
//! `<collision>` geometry, joint `<limit>`s
//! (kept in [`UrdfJoint`] for the user; kane does not enforce position,
//! velocity or effort limits), `<calibration>`, `<safety_controller>`,
//! `<transmission>` (actuator to joint mapping) and `<gazebo>` extensions.

mod import;
mod parse;
mod robot;
mod visuals;

use std::collections::HashMap;
use std::path::Path;

use nalgebra::Isometry3;

use crate::error::Error;
use crate::model::{Body, BodyId, Joint, Parent};

pub use crate::error::urdf::UrdfError;

/// Name of the free joint that carries a floating base.
pub const ROOT_JOINT: &str = "root_joint";

/// How the root link is connected to the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Base {
    /// The root link is the ground (a fixed-base manipulator).
    #[default]
    Fixed,
    /// The root link is on a free joint named [`ROOT_JOINT`] (a legged
    /// robot, a humanoid, a manipulator on a free-flying spacecraft).
    Floating,
}

/// What to do with a joint's `<dynamics damping friction>` when non-zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointDynamics {
    /// Refuse with [`UrdfError::JointDynamics`] (the default: nothing in the
    /// file is dropped without the user's say).
    #[default]
    Reject,
    /// Load the rigid-body dynamics only (what Pinocchio's ABA computes);
    /// the values stay readable in [`UrdfJoint`].
    Ignore,
    /// Apply the damping as a viscous [`JointForce`](crate::JointForce) `−damping · rate` on
    /// each moving joint; non-zero friction is still refused.
    ViscousDamping,
}

/// What to do with a `<mimic>` element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MimicJoints {
    /// Refuse with [`UrdfError::Mimic`] (the default).
    #[default]
    Reject,
    /// Load the mimicking joint as an independent joint with its own
    /// coordinate (as Pinocchio's URDF parser does by default); the coupling
    /// is then the user's to impose (by prescribing, or a force).
    Independent,
}

/// Options of [`load_str`] and [`load_file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct UrdfOptions {
    base: Base,
    joint_dynamics: JointDynamics,
    mimic: MimicJoints,
}

impl UrdfOptions {
    /// A fixed base; joint dynamics and mimic refused.
    pub fn fixed_base() -> UrdfOptions {
        UrdfOptions::default()
    }

    /// A floating base; joint dynamics and mimic refused.
    pub fn floating_base() -> UrdfOptions {
        UrdfOptions {
            base: Base::Floating,
            ..UrdfOptions::default()
        }
    }

    /// Sets the base.
    pub fn with_base(mut self, base: Base) -> UrdfOptions {
        self.base = base;
        self
    }

    /// Sets the rule for joint damping and friction.
    pub fn with_joint_dynamics(mut self, rule: JointDynamics) -> UrdfOptions {
        self.joint_dynamics = rule;
        self
    }

    /// Sets the rule for mimic joints.
    pub fn with_mimic(mut self, rule: MimicJoints) -> UrdfOptions {
        self.mimic = rule;
        self
    }

    /// The base.
    pub fn base(&self) -> Base {
        self.base
    }
}

/// The URDF type of an imported joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfJointType {
    /// Bounded rotation (the bounds are not enforced).
    Revolute,
    /// Unbounded rotation.
    Continuous,
    /// Translation.
    Prismatic,
    /// A weld (the child is merged into its parent's body).
    Fixed,
}

/// A URDF joint as imported, with the data kane keeps for the user but does
/// not apply (limits) or applies only by option (damping, friction).
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// The joint's name.
    pub name: String,
    /// Its URDF type.
    pub joint_type: UrdfJointType,
    /// Parent link.
    pub parent_link: String,
    /// Child link.
    pub child_link: String,
    /// The body the joint moves (`None` for a fixed joint).
    pub body: Option<BodyId>,
    /// Position limits (rad or m; zero when absent).
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Effort limit (N m or N).
    pub effort: f64,
    /// Velocity limit (rad/s or m/s).
    pub velocity: f64,
    /// Viscous damping coefficient (N m s/rad or N s/m; zero when absent).
    pub damping: f64,
    /// Coulomb friction (N m or N; zero when absent).
    pub friction: f64,
}

/// Where a link sits once the robot is loaded.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFrame {
    /// The body carrying the link, or the ground for links welded to a fixed
    /// base.
    pub parent: Parent,
    /// The link frame's pose in that body's frame (or in E).
    pub pose: Isometry3<f64>,
}

/// A body to add, with its joint, in the order of addition.
#[derive(Debug, Clone)]
struct Staged {
    body: Body,
    /// Index of the parent in the staged list (`None`: the ground).
    parent: Option<usize>,
    joint: Joint,
    damping: f64,
}

/// A loaded robot, not yet a [`Model`](crate::Model): prescribe joints, then
/// [`build`](Self::build) it, or take the [`ModelBuilder`](crate::ModelBuilder) to add forces and
/// bodies with [`into_builder`](Self::into_builder).
///
/// Body ids are those the built model will have: the robot's bodies come
/// first, in the order described in the [module docs](self).
#[derive(Debug, Clone)]
pub struct UrdfRobot {
    name: String,
    staged: Vec<Staged>,
    joints: Vec<UrdfJoint>,
    joint_index: HashMap<String, usize>,
    links: HashMap<String, LinkFrame>,
    viscous_damping: bool,
    /// Body 0 is the root on a free joint.
    floating: bool,
    /// The tag of the builder the robot's bodies will be added to, so that the
    /// ids handed out before building are valid in the built model.
    tag: u64,
    /// Each link's drawable `<visual>` elements, in file order.
    visuals: Vec<LinkVisual>,
    /// `link: what` for each visual element that cannot be drawn.
    skipped_visuals: Vec<String>,
}

/// A drawable `<visual>` element of a link, in the link frame.
#[derive(Debug, Clone)]
struct LinkVisual {
    link: String,
    geometry: crate::visual::Geometry,
    origin: Isometry3<f64>,
    color: Option<crate::visual::Color>,
}

/// Loads a robot from URDF text.
///
/// Errors: [`Error::Urdf`] with the [`UrdfError`] naming the element;
/// [`Error::Build`] with [`BuildError::InvalidMass`](crate::BuildError::InvalidMass), [`BuildError::InvalidInertia`](crate::BuildError::InvalidInertia) naming the link;
/// [`BuildError::InvalidAxis`](crate::BuildError::InvalidAxis) naming the joint.
pub fn load_str(urdf: &str, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    parse::check_nesting(urdf)?;
    let robot = urdf_rs::read_from_string(urdf).map_err(|e| UrdfError::Parse {
        message: e.to_string(),
    })?;
    import::import(&robot, options)
}

/// Loads a robot from a URDF file (see [`load_str`]). Mesh files named by
/// the geometry are not opened.
pub fn load_file(path: impl AsRef<Path>, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| UrdfError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    load_str(&text, options)
}
