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
//!   is built; [`UrdfRobot::into_builder`] hands over a [`ModelBuilder`] for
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
//! non-finite number; a negative mass ([`Error::InvalidMass`] naming the
//! link). Inertia tensors are checked (positive semi-definite, triangle
//! inequality) on the bodies kane simulates, the composites of welded
//! groups, by [`Body::new`] ([`Error::InvalidInertia`] naming the group's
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

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use thiserror::Error as ThisError;

use crate::JointForce;
use crate::error::Error;
use crate::model::{Body, BodyId, Joint, ModelBuilder, Parent, parallel_axis};
use crate::motion::PrescribedMotion;

/// Name of the free joint that carries a floating base.
pub const ROOT_JOINT: &str = "root_joint";

/// Why a URDF description cannot be loaded. Joined into [`Error`] as
/// [`Error::Urdf`].
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file cannot be read.
    #[error("cannot read URDF file `{path}`: {message}")]
    Io {
        /// The path given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The text is not well-formed URDF (XML syntax, a missing required
    /// attribute, an unknown joint type, a malformed number).
    #[error("URDF parse error: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// The description has no `<link>`.
    #[error("the URDF has no links")]
    NoLinks,
    /// Two links have the same name.
    #[error("link name `{link}` is used twice")]
    DuplicateLink {
        /// The repeated name.
        link: String,
    },
    /// Two joints have the same name (or a joint is named [`ROOT_JOINT`]
    /// on a floating base).
    #[error("joint name `{joint}` is used twice")]
    DuplicateJoint {
        /// The repeated name.
        joint: String,
    },
    /// A joint names a parent or child link that is not defined.
    #[error("joint `{joint}` names link `{link}`, which is not defined")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The undefined link.
        link: String,
    },
    /// A joint type kane does not import (`planar`, `floating`, `spherical`).
    #[error(
        "joint `{joint}`: type `{joint_type}` is not supported (revolute, continuous, prismatic and fixed are)"
    )]
    UnsupportedJointType {
        /// The joint.
        joint: String,
        /// Its URDF type.
        joint_type: &'static str,
    },
    /// A `<mimic>` element: a joint coupled to another is a kinematic
    /// constraint, which a tree of independent coordinates cannot honour.
    #[error(
        "joint `{joint}`: <mimic joint=\"{mimicked}\"> is not supported (MimicJoints::Independent loads it as an independent joint)"
    )]
    Mimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it mimics.
        mimicked: String,
    },
    /// A link is the child of two joints: a closed kinematic loop.
    #[error("link `{link}` is the child of two joints, `{first}` and `{second}` (a closed loop)")]
    MultipleParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second one.
        second: String,
    },
    /// Some links form a cycle of joints not connected to the root.
    #[error(
        "the joints through link `{link}` form a closed loop (it cannot be reached from the root)"
    )]
    ClosedLoop {
        /// A link on the cycle.
        link: String,
    },
    /// No link, or more than one, is free of a parent joint: the
    /// description is not one tree.
    #[error(
        "the URDF has {count} root links (links that are no joint's child){}, it must have exactly one",
        if .links.is_empty() { String::new() } else { format!(": {}", .links.join(", ")) }
    )]
    RootCount {
        /// Number of root links.
        count: usize,
        /// The first few of them.
        links: Vec<String>,
    },
    /// A group of links welded together carries no mass but moves (on a
    /// moving joint, or as a floating base).
    #[error(
        "link `{link}` on joint `{joint}` has no mass (nor any massive link welded to it), so it cannot move as a rigid body"
    )]
    MasslessLink {
        /// The link.
        link: String,
        /// The joint it moves on.
        joint: String,
    },
    /// A link has zero mass but a non-zero inertia tensor.
    #[error("link `{link}`: mass is zero but the inertia tensor is not")]
    InertiaWithoutMass {
        /// The link.
        link: String,
    },
    /// A joint has non-zero damping or friction, which
    /// [`JointDynamics::Reject`] refuses (and
    /// [`JointDynamics::ViscousDamping`] for friction).
    #[error(
        "joint `{joint}`: <dynamics damping=\"{damping}\" friction=\"{friction}\"> is not modelled (choose JointDynamics::Ignore or JointDynamics::ViscousDamping)"
    )]
    JointDynamics {
        /// The joint.
        joint: String,
        /// Its viscous damping, N m s/rad or N s/m.
        damping: f64,
        /// Its Coulomb friction, N m or N.
        friction: f64,
    },
    /// A number in the description is NaN or infinite.
    #[error("{element} `{name}`: {attribute} has a non-finite value {value}")]
    NonFinite {
        /// `"link"` or `"joint"`.
        element: &'static str,
        /// Its name.
        name: String,
        /// Which attribute (`"origin xyz"`, `"mass"`, ...).
        attribute: &'static str,
        /// The value.
        value: f64,
    },
    /// [`UrdfRobot::prescribe`] was given a joint the robot does not have.
    #[error("the robot has no joint named `{joint}`")]
    UnknownJoint {
        /// The name given.
        joint: String,
    },
    /// [`UrdfRobot::prescribe`] was given a fixed joint (welded links have
    /// no coordinate) or the floating base's free joint.
    #[error(
        "joint `{joint}` has no single coordinate to prescribe (only revolute, continuous and prismatic joints can be)"
    )]
    NotPrescribable {
        /// The joint.
        joint: String,
    },
}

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
    /// Apply the damping as a viscous [`JointForce`] `−damping · rate` on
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
/// [`build`](Self::build) it, or take the [`ModelBuilder`] to add forces and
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
/// [`Error::InvalidMass`], [`Error::InvalidInertia`] naming the link;
/// [`Error::InvalidAxis`] naming the joint.
pub fn load_str(urdf: &str, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    check_nesting(urdf)?;
    let robot = urdf_rs::read_from_string(urdf).map_err(|e| UrdfError::Parse {
        message: e.to_string(),
    })?;
    import(&robot, options)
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

impl UrdfRobot {
    /// The robot's name (the `<robot name>` attribute).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of bodies the robot adds.
    pub fn num_bodies(&self) -> usize {
        self.staged.len()
    }

    /// Every URDF joint, in file order.
    pub fn joints(&self) -> &[UrdfJoint] {
        &self.joints
    }

    /// The URDF joint named `name`.
    pub fn joint(&self, name: &str) -> Option<&UrdfJoint> {
        self.joint_index.get(name).map(|&i| &self.joints[i])
    }

    /// The body a URDF joint moves (`None` for a fixed or unknown joint; on
    /// a floating base [`ROOT_JOINT`] names the root's body).
    pub fn joint_body(&self, name: &str) -> Option<BodyId> {
        match self.joint_index.get(name) {
            Some(&i) => self.joints[i].body,
            None => (self.floating && name == ROOT_JOINT).then_some(BodyId {
                index: 0,
                model: self.tag,
            }),
        }
    }

    /// Where link `name` sits: its body (or the ground) and its pose there.
    pub fn link_frame(&self, name: &str) -> Option<&LinkFrame> {
        self.links.get(name)
    }

    /// Range in q of joint `name`'s coordinates in the model this robot
    /// builds (empty for a prescribed joint), or `None` if the robot has no
    /// such moving joint. O(n) in the number of bodies.
    pub fn q_range(&self, name: &str) -> Option<std::ops::Range<usize>> {
        let k = self.joint_body(name)?.index;
        let start: usize = self.staged[..k].iter().map(|s| s.joint.nq()).sum();
        Some(start..start + self.staged[k].joint.nq())
    }

    /// Range in u of joint `name`'s speeds (see [`q_range`](Self::q_range)).
    pub fn u_range(&self, name: &str) -> Option<std::ops::Range<usize>> {
        let k = self.joint_body(name)?.index;
        let start: usize = self.staged[..k].iter().map(|s| s.joint.nu()).sum();
        Some(start..start + self.staged[k].joint.nu())
    }

    /// Prescribes the coordinate of the revolute, continuous or prismatic
    /// joint `name` as `motion` (rad or m, a function of time). The joint
    /// then has no coordinate in q nor speed in u.
    ///
    /// Errors: [`UrdfError::UnknownJoint`], [`UrdfError::NotPrescribable`]
    /// for a fixed joint or the floating base.
    pub fn prescribe(
        &mut self,
        name: &str,
        motion: impl PrescribedMotion + 'static,
    ) -> Result<&mut UrdfRobot, Error> {
        if self.floating && name == ROOT_JOINT {
            return Err(UrdfError::NotPrescribable {
                joint: name.to_owned(),
            }
            .into());
        }
        let Some(info) = self.joint(name) else {
            return Err(UrdfError::UnknownJoint {
                joint: name.to_owned(),
            }
            .into());
        };
        let Some(BodyId { index: k, .. }) = info.body else {
            return Err(UrdfError::NotPrescribable {
                joint: name.to_owned(),
            }
            .into());
        };
        let s = &mut self.staged[k];
        s.joint = s.joint.clone().prescribed(motion);
        Ok(self)
    }

    /// A [`ModelBuilder`] holding the robot's bodies (ids as documented), to
    /// add force elements and further bodies to.
    pub fn into_builder(self) -> Result<ModelBuilder, Error> {
        let mut builder = ModelBuilder::with_tag(self.tag);
        let mut ids = Vec::new();
        ids.try_reserve(self.staged.len()).map_err(|_| {
            // Merge of the ODE error split: the allocation variant moved
            // to OdeError; a URDF-layer variant would fit better.
            Error::Ode(crate::ode::OdeError::DimensionTooLarge {
                what: "the URDF robot's bodies",
                dim: self.staged.len(),
            })
        })?;
        for s in self.staged {
            let parent = match s.parent {
                None => Parent::Ground,
                Some(p) => Parent::Body(ids[p]),
            };
            let id = builder.add_body(s.body, parent, s.joint)?;
            if self.viscous_damping && s.damping != 0.0 {
                let d = s.damping;
                builder.add_force(JointForce::new(id, move |_t, _q, rate| -d * rate));
            }
            ids.push(id);
        }
        Ok(builder)
    }

    /// The links' `<visual>` boxes, cylinders and spheres as a visual model
    /// of `model`, the model built from this robot (call it on a clone kept
    /// before [`build`](Self::build)): each shape on the body carrying its
    /// link, placed by the link frame and the visual `origin`, in its material
    /// colour (the robot-level `<material>` of that name if the visual names
    /// one without a colour; grey if none). Bodies without visuals are not
    /// drawn. Errors: [`VisualError::Model`](crate::visual::VisualError::Model)
    /// with [`Error::ForeignBody`] when `model` was not built from this robot;
    /// a visual geometry with a negative or non-finite size.
    ///
    /// ```
    /// use kane::urdf::{self, UrdfOptions};
    /// let text = r#"<robot name="p">
    ///   <link name="base"/>
    ///   <link name="bob">
    ///     <inertial><mass value="2"/>
    ///       <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    ///     <visual><origin xyz="0 0 -1"/><geometry><sphere radius="0.1"/></geometry></visual>
    ///     <visual><geometry><mesh filename="bob.stl"/></geometry></visual>
    ///   </link>
    ///   <joint name="hinge" type="continuous">
    ///     <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
    ///   </joint>
    /// </robot>"#;
    /// let robot = urdf::load_str(text, &UrdfOptions::fixed_base())?;
    /// let model = robot.clone().build()?;
    /// let visuals = robot.visual_model(&model)?;
    /// let bob = model.body_id("bob").unwrap();
    /// let sphere = &visuals.visuals(bob)?[0];
    /// assert_eq!(sphere.geometry, kane::visual::Geometry::Sphere { radius: 0.1 });
    /// assert_eq!(sphere.placement.translation.vector, nalgebra::Vector3::new(0.0, 0.0, -1.0));
    /// assert_eq!(visuals.visuals(bob)?.len(), 1);
    /// assert_eq!(robot.skipped_visuals(), ["bob: mesh `bob.stl`"]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn visual_model(
        &self,
        model: &crate::Model,
    ) -> Result<crate::visual::VisualModel, crate::visual::VisualError> {
        use crate::visual::{Color, Visual, VisualModel};
        let mut out = VisualModel::empty(model);
        for v in &self.visuals {
            let Some(frame) = self.links.get(&v.link) else {
                continue;
            };
            if let Parent::Body(body) = frame.parent {
                model.check_body(body)?;
                let color = v.color.unwrap_or(Color::rgb(160, 160, 160));
                out.push(body, Visual::new(v.geometry, frame.pose * v.origin, color)?)?;
            }
        }
        Ok(out)
    }

    /// The `<visual>` elements [`visual_model`](Self::visual_model) cannot
    /// draw, as `link: what` (meshes, capsules, visuals of links welded to a
    /// fixed base).
    pub fn skipped_visuals(&self) -> Vec<String> {
        let on_ground = self.visuals.iter().filter(|v| {
            self.links
                .get(&v.link)
                .is_none_or(|f| f.parent == Parent::Ground)
        });
        self.skipped_visuals
            .iter()
            .cloned()
            .chain(on_ground.map(|v| format!("{}: on the ground (fixed base)", v.link)))
            .collect()
    }

    /// The model of the robot alone (no force elements, unless viscous joint
    /// damping was asked for).
    pub fn build(self) -> Result<crate::Model, Error> {
        self.into_builder()?.build()
    }
}

// ----- the import ------------------------------------------------------------

/// Deepest element nesting accepted. URDF needs about 5 levels
/// (robot/link/visual/geometry/mesh); the XML layers below recurse once per
/// level, so a pathological depth would overflow the stack and abort.
const MAX_NESTING: usize = 64;

/// Refuses elements nested deeper than [`MAX_NESTING`], by one linear scan
/// of the tags (comments, CDATA, processing instructions and quoted
/// attribute values skipped). Malformed markup is left to the parser.
fn check_nesting(text: &str) -> Result<(), UrdfError> {
    let b = text.as_bytes();
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    let (mut i, mut depth) = (0, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // A start tag: find its end outside quoted attribute values.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(UrdfError::Parse {
                        message: format!("elements are nested deeper than {MAX_NESTING} levels"),
                    });
                }
            }
            i = j + 1;
        }
    }
    Ok(())
}

fn finite3(
    element: &'static str,
    name: &str,
    attribute: &'static str,
    v: &[f64; 3],
) -> Result<Vector3<f64>, UrdfError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(UrdfError::NonFinite {
            element,
            name: name.to_owned(),
            attribute,
            value,
        }),
        None => Ok(Vector3::new(v[0], v[1], v[2])),
    }
}

/// A URDF pose: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
fn pose(element: &'static str, name: &str, p: &urdf_rs::Pose) -> Result<Isometry3<f64>, UrdfError> {
    let xyz = finite3(element, name, "origin xyz", &p.xyz)?;
    let rpy = finite3(element, name, "origin rpy", &p.rpy)?;
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rpy.z)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), rpy.y)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), rpy.x);
    Ok(Isometry3::from_parts(Translation3::from(xyz), rotation))
}

/// Each link's drawable visuals in the link frame, and the skipped ones.
fn link_visuals(robot: &urdf_rs::Robot) -> Result<(Vec<LinkVisual>, Vec<String>), Error> {
    use crate::visual::{Color, Geometry};
    let channel = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    let rgba = |c: &urdf_rs::Color| {
        Color::rgb(
            channel(c.rgba.0[0]),
            channel(c.rgba.0[1]),
            channel(c.rgba.0[2]),
        )
    };
    let named: HashMap<&str, Color> = robot
        .materials
        .iter()
        .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(c))))
        .collect();
    let (mut visuals, mut skipped) = (Vec::new(), Vec::new());
    for link in &robot.links {
        for v in &link.visual {
            let geometry = match &v.geometry {
                urdf_rs::Geometry::Box { size } => Geometry::Box {
                    size: Vector3::from(size.0),
                },
                urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, .. } => {
                    skipped.push(format!("{}: mesh `{filename}`", link.name));
                    continue;
                }
                urdf_rs::Geometry::Capsule { .. } => {
                    skipped.push(format!("{}: capsule", link.name));
                    continue;
                }
            };
            let color = v.material.as_ref().and_then(|m| {
                m.color
                    .as_ref()
                    .map(rgba)
                    .or_else(|| named.get(m.name.as_str()).copied())
            });
            visuals.push(LinkVisual {
                link: link.name.clone(),
                geometry,
                origin: pose("visual", &link.name, &v.origin)?,
                color,
            });
        }
    }
    Ok((visuals, skipped))
}

/// Composes two placements, renormalizing the quaternion so that long
/// chains of welded frames stay within the builder's unit-norm check.
fn compose(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Isometry3<f64> {
    let c = a * b;
    Isometry3::from_parts(
        c.translation,
        UnitQuaternion::new_normalize(c.rotation.into_inner()),
    )
}

/// A link's mass properties: mass (kg), centre of mass (m) and inertia
/// tensor about it (kg m²), link-frame components; `None` when massless.
/// The tensor is not checked here: only the composite of a welded group is
/// a body (see [`composite_bodies`]).
struct MassProperties {
    mass: f64,
    center_of_mass: Vector3<f64>,
    inertia: Matrix3<f64>,
}

fn link_mass(link: &urdf_rs::Link) -> Result<Option<MassProperties>, Error> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    let i = &inertial.inertia;
    let entries = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    for (attribute, value) in [("mass", m)]
        .into_iter()
        .chain(entries.iter().map(|&v| ("inertia", v)))
    {
        if !value.is_finite() {
            return Err(UrdfError::NonFinite {
                element: "link",
                name: link.name.clone(),
                attribute,
                value,
            }
            .into());
        }
    }
    if m == 0.0 {
        if entries.iter().any(|&v| v != 0.0) {
            return Err(UrdfError::InertiaWithoutMass {
                link: link.name.clone(),
            }
            .into());
        }
        return Ok(None);
    }
    if m < 0.0 {
        return Err(Error::InvalidMass {
            body: link.name.clone(),
            mass: m,
        });
    }
    let frame = pose("link", &link.name, &inertial.origin)?;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    let r = frame.rotation.to_rotation_matrix();
    Ok(Some(MassProperties {
        mass: m,
        center_of_mass: frame.translation.vector,
        inertia: r.matrix() * tensor * r.matrix().transpose(),
    }))
}

/// The composite body of every welded group, indexed by its host link
/// (`None` for massless groups and non-hosts): the masses summed, the
/// centre of mass averaged, and the inertia about the composite centre by
/// the parallel-axis theorem, all in the host frame. Only the composite is
/// validated by [`Body::new`] (named after the host link): it is the only
/// thing that enters the equations of motion, and published robots weld
/// links whose own tensors are not physical (ANYmal C's camera and hatch
/// links break the triangle inequality) into bodies that are.
fn composite_bodies(
    robot: &urdf_rs::Robot,
    order: &[usize],
    host: &[usize],
    pose_in_host: &[Isometry3<f64>],
) -> Result<Vec<Option<Body>>, Error> {
    let n = robot.links.len();
    let mut parts: Vec<Option<MassProperties>> = Vec::with_capacity(n);
    for link in &robot.links {
        parts.push(link_mass(link)?);
    }
    // In host-frame components.
    for &l in order {
        if let Some(p) = parts[l].as_mut() {
            let x = &pose_in_host[l];
            let r = x.rotation.to_rotation_matrix();
            p.center_of_mass = (x * nalgebra::Point3::from(p.center_of_mass)).coords;
            p.inertia = r.matrix() * p.inertia * r.matrix().transpose();
        }
    }
    let mut mass = vec![0.0; n];
    let mut moment = vec![Vector3::zeros(); n];
    for &l in order {
        if let Some(p) = &parts[l] {
            mass[host[l]] += p.mass;
            moment[host[l]] += p.center_of_mass * p.mass;
        }
    }
    let mut inertia = vec![Matrix3::zeros(); n];
    for &l in order {
        if let Some(p) = &parts[l] {
            let h = host[l];
            let c = moment[h] / mass[h];
            inertia[h] += parallel_axis(&p.inertia, p.mass, &(p.center_of_mass - c));
        }
    }
    let mut bodies = Vec::with_capacity(n);
    for h in 0..n {
        bodies.push(if host[h] == h && mass[h] > 0.0 {
            let c = moment[h] / mass[h];
            // Symmetrize: the rotated tensors are symmetric to round-off only.
            let i = (inertia[h] + inertia[h].transpose()) * 0.5;
            Some(Body::new(robot.links[h].name.clone(), mass[h], c, i)?)
        } else {
            None
        });
    }
    Ok(bodies)
}

fn joint_type_name(t: &urdf_rs::JointType) -> &'static str {
    match t {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

fn import(robot: &urdf_rs::Robot, options: &UrdfOptions) -> Result<UrdfRobot, Error> {
    let tag = crate::model::new_builder_tag();
    let n = robot.links.len();
    if n == 0 {
        return Err(UrdfError::NoLinks.into());
    }
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(n);
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(UrdfError::DuplicateLink {
                link: l.name.clone(),
            }
            .into());
        }
    }

    // Joints: types, names, links, and the parent joint of every link.
    let mut joints = Vec::with_capacity(robot.joints.len());
    let mut joint_index = HashMap::with_capacity(robot.joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; n];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (ji, j) in robot.joints.iter().enumerate() {
        let joint_type = match j.joint_type {
            urdf_rs::JointType::Revolute => UrdfJointType::Revolute,
            urdf_rs::JointType::Continuous => UrdfJointType::Continuous,
            urdf_rs::JointType::Prismatic => UrdfJointType::Prismatic,
            urdf_rs::JointType::Fixed => UrdfJointType::Fixed,
            ref other => {
                return Err(UrdfError::UnsupportedJointType {
                    joint: j.name.clone(),
                    joint_type: joint_type_name(other),
                }
                .into());
            }
        };
        if joint_index.insert(j.name.clone(), ji).is_some()
            || (options.base == Base::Floating && j.name == ROOT_JOINT)
        {
            return Err(UrdfError::DuplicateJoint {
                joint: j.name.clone(),
            }
            .into());
        }
        if let Some(mimic) = &j.mimic
            && options.mimic == MimicJoints::Reject
        {
            return Err(UrdfError::Mimic {
                joint: j.name.clone(),
                mimicked: mimic.joint.clone(),
            }
            .into());
        }
        let (damping, friction) = j
            .dynamics
            .as_ref()
            .map_or((0.0, 0.0), |d| (d.damping, d.friction));
        for (attribute, value) in [
            ("dynamics damping", damping),
            ("dynamics friction", friction),
        ] {
            if !value.is_finite() {
                return Err(UrdfError::NonFinite {
                    element: "joint",
                    name: j.name.clone(),
                    attribute,
                    value,
                }
                .into());
            }
        }
        let moving = joint_type != UrdfJointType::Fixed;
        let refused = match options.joint_dynamics {
            JointDynamics::Reject => damping != 0.0 || friction != 0.0,
            JointDynamics::Ignore => false,
            JointDynamics::ViscousDamping => friction != 0.0,
        };
        if refused && moving {
            return Err(UrdfError::JointDynamics {
                joint: j.name.clone(),
                damping,
                friction,
            }
            .into());
        }
        let find = |link: &str| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: j.name.clone(),
                    link: link.to_owned(),
                })
        };
        let parent = find(&j.parent.link)?;
        let child = find(&j.child.link)?;
        if let Some(first) = parent_joint[child] {
            return Err(UrdfError::MultipleParents {
                link: j.child.link.clone(),
                first: robot.joints[first].name.clone(),
                second: j.name.clone(),
            }
            .into());
        }
        parent_joint[child] = Some(ji);
        children[parent].push(ji);
        joints.push(UrdfJoint {
            name: j.name.clone(),
            joint_type,
            parent_link: j.parent.link.clone(),
            child_link: j.child.link.clone(),
            body: None,
            lower: j.limit.lower,
            upper: j.limit.upper,
            effort: j.limit.effort,
            velocity: j.limit.velocity,
            damping,
            friction,
        });
    }

    let roots: Vec<usize> = (0..n).filter(|&i| parent_joint[i].is_none()).collect();
    if roots.len() != 1 {
        return Err(UrdfError::RootCount {
            count: roots.len(),
            links: roots
                .iter()
                .take(3)
                .map(|&i| robot.links[i].name.clone())
                .collect(),
        }
        .into());
    }
    let root = roots[0];

    // Pass 1, depth first from the root (explicit stack: no recursion limit
    // on long chains): the host group of every link (the first link of its
    // welded group) and the link's pose in the host's frame.
    let mut order = Vec::with_capacity(n);
    let mut host = vec![usize::MAX; n];
    let mut pose_in_host = vec![Isometry3::identity(); n];
    let mut stack = vec![root];
    host[root] = root;
    while let Some(l) = stack.pop() {
        order.push(l);
        // Reverse so that children come out in file order.
        for &ji in children[l].iter().rev() {
            let j = &robot.joints[ji];
            let c = link_index[j.child.link.as_str()];
            let origin = pose("joint", &j.name, &j.origin)?;
            if joints[ji].joint_type == UrdfJointType::Fixed {
                host[c] = host[l];
                pose_in_host[c] = compose(&pose_in_host[l], &origin);
            } else {
                host[c] = c;
            }
            stack.push(c);
        }
    }
    if let Some(l) = (0..n).find(|&l| host[l] == usize::MAX) {
        return Err(UrdfError::ClosedLoop {
            link: robot.links[l].name.clone(),
        }
        .into());
    }

    let mut composite = composite_bodies(robot, &order, &host, &pose_in_host)?;

    // Pass 2: stage the bodies in depth-first order.
    let mut staged: Vec<Staged> = Vec::new();
    staged.try_reserve(n).map_err(|_| {
        Error::Ode(crate::ode::OdeError::DimensionTooLarge {
            what: "the URDF robot's bodies",
            dim: n,
        })
    })?;
    let mut body_of_host: Vec<Option<usize>> = vec![None; n];
    for &l in &order {
        if host[l] != l {
            continue;
        }
        let name = &robot.links[l].name;
        let (parent, joint, damping) = if l == root {
            match options.base {
                Base::Fixed => continue, // the ground
                Base::Floating => (None, Joint::free(ROOT_JOINT), 0.0),
            }
        } else {
            // Every link but the root has a parent joint (one root, checked).
            let Some(ji) = parent_joint[l] else { continue };
            let j = &robot.joints[ji];
            let pl = link_index[j.parent.link.as_str()];
            let placement = compose(&pose_in_host[pl], &pose("joint", &j.name, &j.origin)?);
            let axis = finite3("joint", &j.name, "axis xyz", &j.axis.xyz)?;
            // Finite (checked above), so only a too-short axis is left.
            if axis.norm() <= f64::MIN_POSITIVE.sqrt() {
                return Err(Error::InvalidAxis {
                    joint: j.name.clone(),
                    axis: j.axis.xyz.0,
                });
            }
            let joint = match joints[ji].joint_type {
                UrdfJointType::Prismatic => Joint::prismatic(j.name.clone(), axis),
                _ => Joint::revolute(j.name.clone(), axis),
            };
            (
                body_of_host[host[pl]],
                joint.with_parent_placement(placement),
                joints[ji].damping,
            )
        };
        let Some(body) = composite[l].take() else {
            return Err(UrdfError::MasslessLink {
                link: name.clone(),
                joint: joint.name().to_owned(),
            }
            .into());
        };
        body_of_host[l] = Some(staged.len());
        if let Some(ji) = parent_joint[l] {
            joints[ji].body = Some(BodyId {
                index: staged.len(),
                model: tag,
            });
        }
        staged.push(Staged {
            body,
            parent,
            joint,
            damping,
        });
    }

    let links = (0..n)
        .map(|l| {
            let parent = match body_of_host[host[l]] {
                Some(k) => Parent::Body(BodyId {
                    index: k,
                    model: tag,
                }),
                None => Parent::Ground,
            };
            (
                robot.links[l].name.clone(),
                LinkFrame {
                    parent,
                    pose: pose_in_host[l],
                },
            )
        })
        .collect();

    let (visuals, skipped_visuals) = link_visuals(robot)?;
    Ok(UrdfRobot {
        tag,
        visuals,
        skipped_visuals,
        name: robot.name.clone(),
        staged,
        joints,
        joint_index,
        links,
        viscous_damping: options.joint_dynamics == JointDynamics::ViscousDamping,
        floating: options.base == Base::Floating,
    })
}
