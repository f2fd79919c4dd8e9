//! The crate's error type.
//!
//! Every fallible function of the crate returns [`Error`]. Each variant carries
//! the data a user needs to find what is wrong: the body or joint by name, the
//! index of the offending value, the value itself. The ODE layer has its own
//! error type, [`OdeError`], joined here as [`Error::Ode`] (and converted with
//! `?` both ways).

use thiserror::Error as ThisError;

use crate::ode::OdeError;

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

/// The error type of every fallible operation in `kane`.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum Error {
    // ----- model description -------------------------------------------------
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
    /// A model with no bodies was built.
    #[error("the model has no bodies")]
    EmptyModel,

    // ----- states and evaluation -----------------------------------------------
    /// A state vector (q, u, or an output buffer) has the wrong length.
    #[error("`{what}` has length {found}, expected {expected}")]
    StateLength {
        /// Which vector (`"q"`, `"u"`, `"du/dt"`, `"dq/dt"`, `"y"`, ...).
        what: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A state vector holds NaN or an infinity.
    #[error("`{what}`[{index}] is not finite ({value})")]
    NonFiniteState {
        /// Which vector.
        what: &'static str,
        /// Index of the first non-finite entry.
        index: usize,
        /// The value found there.
        value: f64,
    },
    /// A quaternion in `q` has (near) zero norm and cannot be normalized.
    #[error("joint `{joint}`: quaternion q[{index}..{}] has norm {norm}, cannot be normalized", index + 4)]
    DegenerateQuaternion {
        /// Name of the joint the quaternion belongs to.
        joint: String,
        /// Index in `q` of the quaternion's scalar part.
        index: usize,
        /// Its norm.
        norm: f64,
    },
    /// A prescribed motion, force element or user callback returned NaN or infinity.
    #[error("{source_name} returned a non-finite value at t = {t}")]
    NonFiniteInput {
        /// The motion or force element that misbehaved, by joint or body name.
        source_name: String,
        /// Time of the evaluation.
        t: f64,
    },
    /// The mass matrix is not positive definite: the generalized speed named
    /// has no inertia left once the earlier speeds are accounted for.
    #[error(
        "mass matrix is not positive definite at speed u[{index}] (`{speed}`, of body `{body}` on joint `{joint}`): pivot {pivot}"
    )]
    MassMatrixNotPositiveDefinite {
        /// Index of the generalized speed whose Cholesky pivot failed.
        index: usize,
        /// Its name, `joint/speed` (e.g. `satellite/wx`).
        speed: String,
        /// The body whose joint owns the speed.
        body: String,
        /// That joint.
        joint: String,
        /// The pivot found (<= 0 or NaN).
        pivot: f64,
    },
    /// A workspace was used with a model it was not created for.
    #[error(
        "the workspace was created for a different model ({ws_bodies} bodies, {ws_nu} speeds; this model has {bodies} bodies, {nu} speeds)"
    )]
    WorkspaceMismatch {
        /// Bodies the workspace was sized for.
        ws_bodies: usize,
        /// Speeds the workspace was sized for.
        ws_nu: usize,
        /// Bodies of the model.
        bodies: usize,
        /// Speeds of the model.
        nu: usize,
    },
    /// A buffer of a [`Workspace`](crate::Workspace) cannot be allocated
    /// (its size overflows, or the allocator refused it): typically the
    /// dense nu x nu storage of the mass-matrix path on a model with very
    /// many speeds.
    #[error("cannot allocate the workspace's {what}: {bytes} bytes (the model has {nu} speeds)")]
    WorkspaceTooLarge {
        /// Which buffer.
        what: &'static str,
        /// Its size, bytes.
        bytes: u128,
        /// Speeds of the model.
        nu: usize,
    },
    /// A body index is out of range.
    #[error("body index {index} is out of range (the model has {bodies} bodies)")]
    UnknownBody {
        /// The index given.
        index: usize,
        /// Number of bodies.
        bodies: usize,
    },
    /// A [`BodyId`](crate::BodyId) of another model (or of another
    /// builder) was given: ids do not cross models, since the same index
    /// names a different body there. Look the body up by name
    /// ([`Model::body_id`](crate::Model::body_id)).
    #[error(
        "body id {index} belongs to model #{id_model}, not to this model (#{model}); look bodies up by name to carry them across models"
    )]
    ForeignBody {
        /// The id's body index.
        index: usize,
        /// Tag of the model (or builder) that issued the id.
        id_model: u64,
        /// Tag of the model (or builder) it was given to.
        model: u64,
    },
    /// No joint has this name.
    #[error("no joint is named `{name}`")]
    UnknownName {
        /// The name given.
        name: String,
    },
    /// A state accessor for one kind of joint was given a joint of another
    /// kind (or a prescribed one, which has no entry in q or u).
    #[error("joint `{joint}` is {kind}, not {expected}")]
    JointKindMismatch {
        /// Name of the joint.
        joint: String,
        /// The kind the accessor needs (`"free"`, `"spherical"`, `"revolute or prismatic"`).
        expected: &'static str,
        /// The joint's kind (`"prescribed revolute"` for a prescribed one).
        kind: &'static str,
    },
    /// A generalized speed index is out of range.
    #[error("speed index {index} is out of range (the model has {nu} speeds)")]
    UnknownSpeed {
        /// The index given.
        index: usize,
        /// Number of generalized speeds.
        nu: usize,
    },
    /// A motion constraint failed (see [`ConstraintError`](crate::constraints::ConstraintError)).
    #[error(transparent)]
    Constraint(#[from] crate::constraints::ConstraintError),
    /// A URDF robot description cannot be loaded (the element at fault is
    /// named in the [`UrdfError`](crate::urdf::UrdfError)).
    #[cfg(feature = "urdf")]
    #[error(transparent)]
    Urdf(#[from] crate::urdf::UrdfError),
    // ----- ODE layer (src/ode) ---------------------------------------------------
    /// An error of the ODE layer (tolerances, step sizes, output requests,
    /// non-finite derivatives, ...): see [`OdeError`].
    ///
    /// A multibody evaluation error raised inside an integration is not
    /// wrapped here: it comes back as its own variant.
    #[error(transparent)]
    Ode(OdeError),
}

/// Converts back from the ODE layer: an evaluation error of the crate that
/// travelled through it as [`OdeError::System`] is unwrapped to itself, so
/// users of [`MultibodySystem`](crate::MultibodySystem) see the original
/// error; every other ODE error becomes [`Error::Ode`].
impl From<OdeError> for Error {
    fn from(err: OdeError) -> Self {
        if let OdeError::System(inner) = &err
            && let Some(e) = inner.downcast_ref::<Error>()
        {
            return e.clone();
        }
        Error::Ode(err)
    }
}

/// Carries a crate error through the ODE layer (from a right-hand side or a
/// post-step hook, with `?`): [`Error::Ode`] is unwrapped, anything else
/// travels as [`OdeError::System`] and is unwrapped again by
/// `From<OdeError> for Error`.
impl From<Error> for OdeError {
    fn from(err: Error) -> Self {
        match err {
            Error::Ode(e) => e,
            other => OdeError::system(other),
        }
    }
}
