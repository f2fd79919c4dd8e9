//! Errors of evaluating and querying a built [`Model`](crate::Model): states,
//! workspaces, the kinematics and dynamics views, the model's queries by id,
//! name or speed index, force elements, and evaluation-time options.

use thiserror::Error as ThisError;

/// What went wrong evaluating or querying a built model.
///
/// Joined into [`Error`](crate::Error) as [`Error::Eval`](crate::Error::Eval)
/// (`?` converts), and carried through the ODE layer as
/// [`OdeError::System`](crate::ode::OdeError::System) (`?` converts there
/// too).
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum EvalError {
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
    /// A finite but huge state overflowed the result: speeds of 1e154 and
    /// more square to infinity in the velocity products. The ODE layer's
    /// systems ([`MultibodySystem`](crate::MultibodySystem),
    /// [`ConstrainedSystem`](crate::constraints::ConstrainedSystem)) pass it
    /// to the stepper as a non-finite derivative, which rejects the step and
    /// retries it shorter, as for any non-finite stage.
    #[error(
        "{what} overflows at speed `{speed}` (u[{index}]) at t = {t}: the state is finite but too large"
    )]
    Overflow {
        /// The result that overflowed (`"du/dt"`).
        what: &'static str,
        /// Index of its first non-finite entry.
        index: usize,
        /// The name of that speed (`joint/speed`).
        speed: String,
        /// Time of the evaluation.
        t: f64,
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
    /// A frame index is out of range.
    #[error("frame index {index} is out of range (the model has {frames} frames)")]
    UnknownFrame {
        /// The index given.
        index: usize,
        /// Number of frames.
        frames: usize,
    },
    /// A [`FrameId`](crate::model::FrameId) of another model was given; look
    /// frames up by name ([`Model::frame_id`](crate::Model::frame_id)).
    #[error(
        "frame id {index} belongs to model #{id_model}, not to this model (#{model}); look frames up by name to carry them across models"
    )]
    ForeignFrame {
        /// The id's frame index.
        index: usize,
        /// Tag of the model that issued the id.
        id_model: u64,
        /// Tag of the model it was given to.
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
    /// An evaluation-time parameter is out of its range (a linearization
    /// step, an assembly tolerance, a joint force on a joint kind that has
    /// none, a free-floating system's structure or its singular momentum
    /// map, ...).
    #[error("{context}: parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Where the parameter was given (a joint, a solver, ...).
        context: String,
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// Exact derivatives of the dynamics were asked of a model with a force
    /// element that offers none
    /// ([`ForceElement::add_derivatives`](crate::ForceElement::add_derivatives)
    /// is not implemented for it): no finite difference is substituted.
    /// Also the answer of the time derivatives' accessors
    /// ([`DynamicsDerivatives::tau_wrt_t`](crate::DynamicsDerivatives::tau_wrt_t))
    /// when a prescribed motion gives no jerk or an element does not state
    /// its time dependence
    /// ([`ForceElement::add_time_derivative`](crate::ForceElement::add_time_derivative)).
    #[error("force element `{element}` offers no exact derivatives ({reason})")]
    DerivativesUnavailable {
        /// The element's type name (for a constraint: `constraint `name``;
        /// for a prescribed motion without jerk: `prescribed motion of
        /// joint `name``).
        element: String,
        /// Why (the element's own reason, or that it implements none).
        reason: &'static str,
    },
}

impl EvalError {
    /// [`EvalError::MassMatrixNotPositiveDefinite`] for speed `index` of
    /// `model` (its name, body and joint), with the failing `pivot`.
    pub(crate) fn not_positive_definite(
        model: &super::Model,
        index: usize,
        pivot: f64,
    ) -> EvalError {
        let k = model.speed_body[index];
        EvalError::MassMatrixNotPositiveDefinite {
            index,
            speed: model.speed_names[index].clone(),
            body: model.bodies[k].name().to_owned(),
            joint: model.joints[k].joint.name.clone(),
            pivot,
        }
    }
}
