//! The crate's error type.
//!
//! Every fallible function of the crate returns [`Error`]. Each variant carries
//! the data a user needs to find what is wrong: the body or joint by name, the
//! index of the offending value, the value itself.

use thiserror::Error as ThisError;

/// What is wrong with an inertia tensor given for a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum InertiaDefect {
    /// An entry is NaN or infinite.
    NonFinite,
    /// `I[i][j] != I[j][i]` beyond round-off.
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
    #[error("mass matrix is not positive definite at speed u[{index}] (`{speed}`): pivot {pivot}")]
    MassMatrixNotPositiveDefinite {
        /// Index of the generalized speed whose Cholesky pivot failed.
        index: usize,
        /// Its name, `joint/speed` (e.g. `satellite/wx`).
        speed: String,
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
    /// A generalized speed index is out of range.
    #[error("speed index {index} is out of range (the model has {nu} speeds)")]
    UnknownSpeed {
        /// The index given.
        index: usize,
        /// Number of generalized speeds.
        nu: usize,
    },
    /// A URDF robot description cannot be loaded (the element at fault is
    /// named in the [`UrdfError`](crate::urdf::UrdfError)).
    #[cfg(feature = "urdf")]
    #[error(transparent)]
    Urdf(#[from] crate::urdf::UrdfError),
    // ----- ODE layer (src/ode) ---------------------------------------------------
    /// A tolerance (`rtol`, or `atol` of one component) is not a finite
    /// positive number.
    #[error("tolerance `{name}`[{index}] = {value} must be finite and positive")]
    InvalidTolerance {
        /// `"rtol"` or `"atol"`.
        name: &'static str,
        /// Component index (0 for a scalar tolerance).
        index: usize,
        /// The value given.
        value: f64,
    },
    /// A step size, step bound, step count or output interval is not a finite
    /// positive number (`h_min` may be zero, `h_max` may be infinite).
    #[error("`{name}` = {value} is invalid: it must be finite and positive")]
    InvalidStepSize {
        /// Which setting (`"h_init"`, `"h_min"`, `"h_max"`, `"h"`, `"steps"`,
        /// `"output interval"`).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The minimum step size exceeds the maximum one.
    #[error("minimum step size {h_min} exceeds the maximum step size {h_max}")]
    StepBounds {
        /// The minimum step size given.
        h_min: f64,
        /// The maximum step size given.
        h_max: f64,
    },
    /// The start or end time of an integration is not finite.
    #[error("integration span [{t0}, {t_end}] is not finite")]
    InvalidSpan {
        /// Start time.
        t0: f64,
        /// End time.
        t_end: f64,
    },
    /// The right-hand side f(t, y) returned NaN or an infinity (at the initial
    /// state, or in every retry of a step with a smaller step size).
    #[error("the derivative is not finite at t = {t}: dy/dt[{index}] = {value}")]
    NonFiniteDerivative {
        /// Time of the evaluation that failed.
        t: f64,
        /// Index of the first non-finite component.
        index: usize,
        /// The value found there.
        value: f64,
    },
    /// The step-size controller asked for a step smaller than the minimum
    /// (`h_min`, or the round-off floor `10 eps |t|`).
    #[error("step size {h} at t = {t} is below the minimum {h_min}")]
    StepSizeTooSmall {
        /// Time at which the step was attempted.
        t: f64,
        /// The step size asked for (signed).
        h: f64,
        /// The minimum in force there.
        h_min: f64,
    },
    /// The integration needed more accepted steps than allowed.
    #[error("maximum number of steps ({max_steps}) reached at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// A requested output time lies outside the integration span.
    #[error("output time [{index}] = {time} is outside the span [{t0}, {t_end}]")]
    OutputTimeOutsideSpan {
        /// Index in the list of output times.
        index: usize,
        /// The time given.
        time: f64,
        /// Start of the span.
        t0: f64,
        /// End of the span.
        t_end: f64,
    },
    /// Requested output times are not strictly monotonic in the direction of
    /// integration.
    #[error(
        "output times must be strictly monotonic in the direction of integration: [{index}] = {time} follows {previous}"
    )]
    OutputTimesNotMonotonic {
        /// Index of the offending time.
        index: usize,
        /// The time given there.
        time: f64,
        /// The time before it.
        previous: f64,
    },
    /// An event function returned NaN or an infinity.
    #[error("event function {index} returned {value} at t = {t}")]
    NonFiniteEvent {
        /// Index of the event (order of registration).
        index: usize,
        /// Time of the evaluation.
        t: f64,
        /// The value returned.
        value: f64,
    },
    /// Output at requested times or event location was asked of a stepper
    /// that has no dense output.
    #[error("the stepper has no dense output, which output at requested times and events need")]
    DenseOutputUnavailable,
    /// A fixed step (of [`Rk4`](crate::ode::Rk4)) is too small to resolve on
    /// the span: the step count is not finite, or the step is below
    /// 4·eps·max(|t0|, |t_end|), where consecutive times t0 + k·h are no
    /// longer distinct and increasing in floating point.
    #[error(
        "`{name}` = {value} cuts the span [{t0}, {t_end}] into {steps} steps of {h}, too small to resolve (the step must be at least {h_min})"
    )]
    FixedStepTooSmall {
        /// Which setting (`"h"` or `"steps"`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// Start of the span.
        t0: f64,
        /// End of the span.
        t_end: f64,
        /// The step count it implies (may be infinite).
        steps: f64,
        /// The signed step size it implies.
        h: f64,
        /// The smallest step resolvable on the span.
        h_min: f64,
    },
    /// Uniform output ([`Output::Interval`](crate::ode::Output::Interval))
    /// would record more points than the limit.
    #[error(
        "output interval {dt} on [{t0}, {t_end}] asks for {count} output points, more than the limit {max}"
    )]
    TooManyOutputs {
        /// The output interval given.
        dt: f64,
        /// Start of the span.
        t0: f64,
        /// End of the span.
        t_end: f64,
        /// Number of output points it implies (may be infinite).
        count: f64,
        /// The limit.
        max: usize,
    },
    /// The buffers of a stepper for this state dimension cannot be
    /// allocated (the size overflows, or the allocator refused).
    #[error("cannot allocate the buffers of {what} for a state of dimension {dim}")]
    DimensionTooLarge {
        /// Which stepper.
        what: &'static str,
        /// The dimension given.
        dim: usize,
    },
    /// A stepper returned a time that does not advance towards `t_end` or
    /// passes it.
    #[error(
        "the stepper went from t = {t} to t = {t_new}, which does not advance towards t_end = {t_end} without passing it"
    )]
    StepperNoProgress {
        /// Time before the step.
        t: f64,
        /// Time the stepper returned.
        t_new: f64,
        /// End of the span.
        t_end: f64,
    },
}
