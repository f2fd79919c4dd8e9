//! Errors of describing a model: the [`Body`](crate::Body) and force-element
//! constructors, [`ModelBuilder::add_body`](crate::ModelBuilder::add_body)
//! and [`ModelBuilder::build`](crate::ModelBuilder::build).

use thiserror::Error as ThisError;

/// What is wrong with an inertia tensor given for a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InertiaDefect {
    /// An entry is NaN or infinite.
    NonFinite,
    /// `|I[i][j] − I[j][i]|` exceeds
    /// [`INERTIA_SYMMETRY_RTOL`](crate::model::body::INERTIA_SYMMETRY_RTOL)
    /// of the largest entry.
    NotSymmetric,
    /// An eigenvalue (principal moment) is negative.
    NegativePrincipalMoment,
    /// Two principal moments sum to less than the third (`I1 + I2 < I3`),
    /// which no distribution of positive mass can produce.
    TriangleInequality,
}

impl std::fmt::Display for InertiaDefect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let text = match self {
            InertiaDefect::NonFinite => "an entry is NaN or infinite",
            InertiaDefect::NotSymmetric => "it is not symmetric",
            InertiaDefect::NegativePrincipalMoment => "a principal moment is negative",
            InertiaDefect::TriangleInequality => {
                "its principal moments break the triangle inequality I1 + I2 >= I3"
            }
        };
        f.write_str(text)
    }
}

/// What is wrong with a model's description, found while building it.
///
/// Joined into [`Error`](crate::Error) as [`Error::Build`](crate::Error::Build)
/// (`?` converts).
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum BuildError {
    /// A body's mass is not a finite positive number.
    #[error("body `{body}`: mass must be finite and positive, got {mass}")]
    InvalidMass {
        /// Name of the body.
        body: String,
        /// The mass given, in kg.
        mass: f64,
    },
    /// A body's inertia tensor about its centre of mass is not physical.
    #[error("body `{body}`: invalid inertia tensor: {defect}")]
    InvalidInertia {
        /// Name of the body.
        body: String,
        /// What is wrong with the tensor.
        defect: InertiaDefect,
    },
    /// A geometric or physical parameter is out of its range (a negative
    /// length, a NaN centre of mass, a non-finite placement, ...).
    #[error("{context}: parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Where the parameter was given (a body, a joint, a motion, a solver).
        context: String,
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// A joint axis is zero, too short to normalize, or not finite.
    #[error("joint `{joint}`: axis {axis:?} must be finite and non-zero")]
    InvalidAxis {
        /// Name of the joint.
        joint: String,
        /// The axis given, in joint-frame components.
        axis: [f64; 3],
    },
    /// A joint names a parent body that has not been added to the model.
    #[error(
        "joint `{joint}`: parent body index {parent} does not exist (the model has {bodies} bodies so far)"
    )]
    UnknownParent {
        /// Name of the joint.
        joint: String,
        /// The parent index given.
        parent: usize,
        /// How many bodies existed when the joint was added.
        bodies: usize,
    },
    /// Two bodies, or two joints, were given the same name.
    #[error("name `{name}` is used twice (body names and joint names must each be unique)")]
    DuplicateName {
        /// The repeated name.
        name: String,
    },
    /// A joint with more than one degree of freedom (free, spherical) or none
    /// (fixed) was given a prescribed motion; only revolute and prismatic
    /// coordinates can be prescribed.
    #[error("joint `{joint}`: only revolute and prismatic joints can be prescribed")]
    PrescribedMultiDof {
        /// Name of the joint.
        joint: String,
    },
    /// A body has no inertia about an axis its joint rotates it about (a
    /// point mass or a slender rod on a free joint, a point mass on a
    /// spherical joint at its own position, a hinge along a rod): the mass
    /// matrix would be singular in every state. Found by
    /// [`ModelBuilder::build`](crate::ModelBuilder::build), which documents
    /// what it can decide.
    #[error(
        "body `{body}` on joint `{joint}`: no rotational inertia about the body-frame axis {axis:?}, which the joint rotates it about (the mass matrix would be singular)"
    )]
    SingularJointInertia {
        /// Name of the body.
        body: String,
        /// Name of its joint.
        joint: String,
        /// The axis, body-frame components (unit).
        axis: [f64; 3],
    },
    /// A body without mass, with nothing massive welded to it nor any
    /// moving descendant, on a joint that translates it (prismatic, free):
    /// the mass matrix would be singular in every state.
    #[error(
        "body `{body}` on joint `{joint}`: it has no mass (nor anything welded to it), and the joint translates it (the mass matrix would be singular)"
    )]
    MasslessTranslation {
        /// Name of the body.
        body: String,
        /// Name of its joint.
        joint: String,
    },
    /// The model's bodies have no mass in total (every body is
    /// [`Body::massless`](crate::Body::massless)): its centre of mass is
    /// undefined.
    #[error("the model's bodies have no mass in total")]
    NoMass,
    /// A model with no bodies was built.
    #[error("the model has no bodies")]
    EmptyModel,
    /// A parent [`BodyId`](crate::BodyId) returned by another builder (or
    /// model) was given to [`ModelBuilder::add_body`](crate::ModelBuilder::add_body):
    /// ids do not cross builders, since the same index names a different
    /// body there.
    #[error(
        "body id {index} belongs to model #{id_model}, not to this model (#{model}); look bodies up by name to carry them across models"
    )]
    ForeignBody {
        /// The id's body index.
        index: usize,
        /// Tag of the builder (or model) that issued the id.
        id_model: u64,
        /// Tag of the builder it was given to.
        model: u64,
    },
}
