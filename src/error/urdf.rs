//! The URDF layer's error type.

use thiserror::Error as ThisError;

/// Why a URDF description cannot be loaded. Joined into [`Error`](crate::Error) as
/// [`Error::Urdf`](crate::Error::Urdf).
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
    /// The text is not well-formed XML, or its root element is not
    /// `<robot>`.
    #[error("URDF line {line}: {message}")]
    Xml {
        /// The 1-based line where the XML parser stopped.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The text is unexpanded xacro (a `xacro:` element, or a `${...}`
    /// expression): it must be expanded into URDF first, or it would load
    /// as a different robot.
    #[error(
        "URDF line {line}: {what} is xacro, not URDF: expand the file first (`xacro file.urdf.xacro > file.urdf`)"
    )]
    Xacro {
        /// The 1-based line.
        line: usize,
        /// The element or expression found.
        what: String,
    },
    /// An element is not valid URDF: a missing required attribute or
    /// element, a malformed number, a wrong count of numbers, an unknown
    /// joint type.
    #[error("URDF line {line}, {context}: {message}")]
    Invalid {
        /// The 1-based line of the element.
        line: usize,
        /// The link or joint and the element (`link `base`, <inertia>`).
        context: String,
        /// What is wrong.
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
    /// Two joints have the same name (or a joint is named [`ROOT_JOINT`](crate::urdf::ROOT_JOINT)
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
    /// A joint has non-zero damping or friction, which
    /// [`JointDynamics::Reject`](crate::urdf::JointDynamics::Reject) refuses (and
    /// [`JointDynamics::ViscousDamping`](crate::urdf::JointDynamics::ViscousDamping) for friction).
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
    #[error("URDF line {line}, {element} `{name}`: {attribute} has a non-finite value {value}")]
    NonFinite {
        /// The 1-based line of the element.
        line: usize,
        /// `"link"`, `"joint"` or `"material"`.
        element: &'static str,
        /// Its name.
        name: String,
        /// Which attribute (`"origin xyz"`, `"mass"`, ...).
        attribute: &'static str,
        /// The value.
        value: f64,
    },
    /// [`UrdfRobot::prescribe`](crate::urdf::UrdfRobot::prescribe) was given a joint the robot does not have.
    #[error("the robot has no joint named `{joint}`")]
    UnknownJoint {
        /// The name given.
        joint: String,
    },
    /// [`UrdfRobot::prescribe`](crate::urdf::UrdfRobot::prescribe) was given a fixed joint (welded links have
    /// no coordinate) or the floating base's free joint.
    #[error(
        "joint `{joint}` has no single coordinate to prescribe (only revolute, continuous and prismatic joints can be)"
    )]
    NotPrescribable {
        /// The joint.
        joint: String,
    },
}
