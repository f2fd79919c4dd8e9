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
//! The text is read in one pass (quick-xml) into the URDF elements kane
//! uses, each with its line: every parse error names the element, the link
//! or joint, and the line ([`UrdfError::Xml`], [`UrdfError::Invalid`],
//! [`UrdfError::NonFinite`]). Unexpanded xacro (a `xacro:` element, a
//! `${...}` expression) is refused with [`UrdfError::Xacro`]: expand it
//! first with `xacro file.urdf.xacro > file.urdf`. Every element kane does
//! not read is listed by [`UrdfRobot::ignored_elements`] with its line.
//!
//! - **Links** become bodies. A link's `<inertial>` gives its mass, the
//!   centre of mass (the inertial `origin` xyz) and the inertia tensor in the
//!   inertial frame (rotated by the inertial `origin` rpy), all converted to
//!   the link frame.
//! - **Joints**: `revolute` and `continuous` become [`Joint::revolute`],
//!   `prismatic` becomes [`Joint::prismatic`], about or along the URDF
//!   `axis` (joint-frame components, normalized; default x), `floating`
//!   becomes a [`Joint::free`] (coordinates as for a floating base, relative
//!   to the joint frame), `planar` a [`Joint::planar`] moving in the plane
//!   normal to the `axis`. The joint `origin` (xyz,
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
//!   group (the one on the moving joint, or the root). The built model keeps
//!   every link as a frame of the same name, in file order
//!   ([`Model::frame_id`](crate::Model::frame_id)), whose pose, Jacobian and
//!   bias acceleration the [`Kinematics`](crate::Kinematics) view gives.
//! - **Massless links** (no `<inertial>`, or zero mass): welded to a
//!   massive link they add only their rotational inertia, if any. A group of
//!   welded links without mass on a moving joint (the intermediate links of
//!   a humanoid's hip or shoulder, a massless root under a floating base) is
//!   a [`Body::massless`] carrying the group's rotational inertia (a rotor
//!   whose mass was rounded away, as `bolt`'s feet). It is accepted where
//!   the dynamics is well posed and refused where it is singular, saying
//!   which subtree: at build, a joint whose rigid subtree has no inertia to
//!   move ([`BuildError::SingularJointInertia`](crate::BuildError::SingularJointInertia),
//!   [`BuildError::MasslessTranslation`](crate::BuildError::MasslessTranslation),
//!   naming the body and joint; Pinocchio's ABA divides by zero there); at
//!   evaluation, a state where the descendants do not supply it
//!   ([`EvalError::MassMatrixNotPositiveDefinite`](crate::EvalError::MassMatrixNotPositiveDefinite)
//!   naming the speed, its body and joint). No mass is invented.
//! - **The base**: with [`UrdfOptions::fixed_base`] the root link and the
//!   links welded to it are the ground (frame E, coinciding with the root
//!   link frame); their mass does not enter the dynamics and they are not
//!   bodies; a robot with no moving joint at all is one body welded to the
//!   ground by a [`Joint::fixed`] named [`ROOT_JOINT`] (a model with zero
//!   degrees of freedom). With [`UrdfOptions::floating_base`] the root link's body is on a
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
//! Refused with a [`UrdfError`] naming the element: an unknown joint type
//! (such as the non-standard `spherical`); viscous damping on a `planar`
//! joint (loaded as [`Joint::planar`](crate::Joint::planar) with the URDF
//! `axis` as its normal); `<mimic>` (unless
//! [`MimicJoints::Independent`]); a link that is the child of two joints, a
//! closed loop of joints, several root links; a joint naming an undefined
//! link; non-zero `<dynamics damping friction>` (unless
//! [`JointDynamics::Ignore`] or [`JointDynamics::ViscousDamping`]); a
//! non-finite number; a negative mass ([`BuildError::InvalidMass`](crate::BuildError::InvalidMass) inside [`Error::Build`] naming the
//! link). Inertia tensors are checked (positive semi-definite, triangle
//! inequality, to the round-off tolerances documented at [`Body`]) on the
//! bodies kane simulates, the composites of welded groups, by [`Body::new`]
//! ([`BuildError::InvalidInertia`](crate::BuildError::InvalidInertia) naming the group's
//! first link): only the composite enters the equations of motion, and
//! published robots weld links whose own tensors are not physical (ANYmal
//! C's camera and hatch links) into bodies that are.
//! [`InertiaRule::PositiveSemiDefinite`] accepts tensors that break the
//! triangle inequality, as Pinocchio does.
//!
//! Checked against Pinocchio: 66 of the 69 URDFs of example-robot-data
//! load with a fixed and with a floating base and match Pinocchio's ABA
//! (`tests/urdf_example_robot_data.rs`); the other three cannot be
//! simulated by Pinocchio either (no links; a massless link without
//! inertia on a moving joint, where its ABA returns NaN).
//!
//! Visual geometry does not enter the equations of motion but is kept for
//! drawing: [`UrdfRobot::visual_model`] turns each link's `<visual>` boxes,
//! cylinders and spheres (with their origins and material colours) into a
//! [`VisualModel`](crate::visual::VisualModel) of the built model. Meshes and
//! capsules are skipped and listed by [`UrdfRobot::skipped_visuals`]; so
//! are visuals of links welded to a fixed base (the ground has no visuals).
//!
//! Collision geometry is read for contact: [`UrdfRobot::contact_geometries`]
//! turns each link's `<collision>` boxes and spheres into
//! [`ContactGeometry`](crate::contact::ContactGeometry)s on the body
//! carrying the link (or on the ground, for links welded to a fixed base);
//! meshes, cylinders and capsules are skipped and listed by
//! [`UrdfRobot::skipped_collisions`].
//!
//! Not read, because they do not enter the rigid-body equations of motion,
//! and listed by [`UrdfRobot::ignored_elements`]:
//! `<calibration>`, `<safety_controller>`, `<transmission>` (actuator to
//! joint mapping), `<gazebo>` extensions, textures (a `<texture>` needs no
//! filename), and any element URDF does not define. Joint `<limit>`s are
//! read and kept in [`UrdfJoint`]. Position limits (`lower`, `upper`) of
//! revolute and prismatic joints are enforced only when asked for (off by
//! default): [`UrdfRobot::enforce_joint_limits`] chooses a one-sided
//! spring-damper (added as force elements when the model is built) or an
//! impact at the limit (for [`simulate_with_impacts`](crate::contact::simulate_with_impacts)), and
//! [`UrdfRobot::joint_limits`] lists them. Velocity and effort limits are
//! not enforced.

mod collisions;
mod description;
mod import;
mod limits;
mod parse;
mod robot;
mod visuals;
mod xml;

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

/// Which inertia tensors of a body (a welded group's composite) are
/// accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InertiaRule {
    /// Physical tensors only (the default): symmetric, positive
    /// semi-definite, principal moments satisfying the triangle inequality
    /// `I1 + I2 >= I3`, each to round-off (see [`Body::new`]); otherwise
    /// [`BuildError::InvalidInertia`](crate::BuildError::InvalidInertia) naming the link.
    #[default]
    Physical,
    /// Also tensors that break the triangle inequality (no distribution of
    /// mass has them, but the mass matrix stays positive definite and the
    /// motion defined): what Pinocchio loads. Romeo's `romeo_small.urdf`
    /// has shoulder and elbow tensors 80 % short of it. Symmetry and
    /// positive semi-definiteness are still required.
    PositiveSemiDefinite,
}

/// Options of [`load_str`] and [`load_file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct UrdfOptions {
    base: Base,
    joint_dynamics: JointDynamics,
    mimic: MimicJoints,
    inertia: InertiaRule,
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

    /// Sets the rule for inertia tensors.
    pub fn with_inertia(mut self, rule: InertiaRule) -> UrdfOptions {
        self.inertia = rule;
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
    /// Bounded rotation (the bounds are enforced only by
    /// [`UrdfRobot::enforce_joint_limits`]).
    Revolute,
    /// Unbounded rotation.
    Continuous,
    /// Translation.
    Prismatic,
    /// A weld (the child is merged into its parent's body).
    Fixed,
    /// Six degrees of freedom: a [`Joint::free`] (coordinates as for a
    /// floating base, relative to the joint frame).
    Floating,
    /// Three degrees of freedom in the plane normal to the URDF `axis`
    /// (given in the joint frame): a [`Joint::planar`] with that normal,
    /// `q = (x, y, θ)`, `u = (v_x, v_y, ω)` as that joint documents. It
    /// cannot be prescribed, and viscous damping on it is refused.
    Planar,
}

/// An element of the file the importer does not read (`<gazebo>`, `<transmission>`, `<calibration>`, a texture, anything
/// unknown): listed by [`UrdfRobot::ignored_elements`] so that nothing in a
/// file is dropped unseen. Its content is not read either.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IgnoredElement {
    /// Where it is: `link `base_link` <sensor>`, `<robot> <gazebo>`.
    pub path: String,
    /// The 1-based line of its start tag.
    pub line: usize,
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
    /// The link names in file order: the order of the model's frames.
    link_names: Vec<String>,
    viscous_damping: bool,
    /// How the `<limit>`s are enforced (`None`: not enforced, the default;
    /// see [`UrdfRobot::enforce_joint_limits`]).
    limit_enforcement: Option<crate::contact::LimitEnforcement>,
    /// Body 0 is the root on a free joint.
    floating: bool,
    /// The tag of the builder the robot's bodies will be added to, so that the
    /// ids handed out before building are valid in the built model.
    tag: u64,
    /// Each link's drawable `<visual>` elements, in file order.
    visuals: Vec<LinkVisual>,
    /// `link: what` for each visual element that cannot be drawn.
    skipped_visuals: Vec<String>,
    /// Each link's `<collision>` shapes kane's contact supports.
    collisions: Vec<LinkCollision>,
    /// `link: what` for each collision element that is not a contact shape.
    skipped_collisions: Vec<String>,
    /// The elements not read, in file order.
    ignored: Vec<IgnoredElement>,
}

/// A drawable `<visual>` element of a link, in the link frame.
#[derive(Debug, Clone)]
struct LinkVisual {
    link: String,
    geometry: crate::visual::Geometry,
    origin: Isometry3<f64>,
    color: Option<crate::visual::Color>,
}

/// A `<collision>` element of a link as a contact shape, in the link frame.
#[derive(Debug, Clone)]
struct LinkCollision {
    link: String,
    shape: crate::contact::Shape,
    origin: Isometry3<f64>,
}

/// Loads a robot from URDF text.
///
/// Errors: [`Error::Urdf`] with the [`UrdfError`] naming the element;
/// [`Error::Build`] with [`BuildError::InvalidMass`](crate::BuildError::InvalidMass), [`BuildError::InvalidInertia`](crate::BuildError::InvalidInertia) naming the link;
/// [`BuildError::InvalidAxis`](crate::BuildError::InvalidAxis) naming the joint.
pub fn load_str(urdf: &str, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    let document = xml::parse(urdf)?;
    let robot = description::read(&document)?;
    drop(document);
    import::import(robot, options)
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
