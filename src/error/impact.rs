//! Errors of rigid impacts and joint limits (`kane::contact`), each naming
//! the contact, joint or parameter at fault.
//!
//! They reach users as [`Error::Impact`](crate::Error::Impact).

use thiserror::Error as ThisError;

/// What went wrong with a rigid impact, a joint limit or an event-driven run.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum ImpactError {
    /// A parameter is out of its domain (a restitution outside `[0, 1]`, a
    /// negative friction coefficient or stiffness, a zero normal, a NaN).
    #[error("{context}: {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Where the parameter was given (a contact, a joint limit, the options).
        context: String,
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// A joint limit with `lower >= upper`, or a NaN bound.
    #[error("joint `{joint}`: limits lower = {lower}, upper = {upper} must satisfy lower < upper")]
    InvalidLimit {
        /// The joint.
        joint: String,
        /// Lower bound (rad or m).
        lower: f64,
        /// Upper bound (rad or m).
        upper: f64,
    },
    /// A joint limit on a joint that is not revolute or prismatic.
    #[error("joint `{joint}`: limits apply to revolute and prismatic joints only")]
    NotOneDof {
        /// The joint.
        joint: String,
    },
    /// An impact at the limit of a prescribed joint: its speed is not free,
    /// the drive holds it (use a spring-damper limit, whose force the drive
    /// takes up, or none).
    #[error("joint `{joint}` is prescribed: its limit cannot be an impact (its speed is not free)")]
    PrescribedJoint {
        /// The joint.
        joint: String,
    },
    /// A spring-damper limit was given to the event-driven run: it is a force
    /// element of the model ([`install_joint_limits`](crate::contact::install_joint_limits)).
    #[error(
        "joint `{joint}`: a spring-damper limit is a force element of the model, not an impact of the run"
    )]
    SpringLimitInRun {
        /// The joint.
        joint: String,
    },
    /// An approaching contact (normal velocity `normal_velocity < 0`) whose
    /// point no free speed can move along its normal (it is on the ground or
    /// moved by prescribed joints only): the impulse would be infinite.
    #[error(
        "contact {contact}: approaching at {normal_velocity} but no free speed moves it along its normal"
    )]
    Immovable {
        /// Index of the contact in the impact set.
        contact: usize,
        /// Normal velocity before the impact.
        normal_velocity: f64,
    },
    /// No impulse satisfies the Coulomb law at the contact (found neither a
    /// sticking nor a sliding solution; a Painlevé-like inconsistency of a
    /// strongly coupled contact with a large friction coefficient).
    #[error("contact {contact}: no impulse satisfies Coulomb's law (friction {friction})")]
    NoCoulombSolution {
        /// Index of the contact in the impact set.
        contact: usize,
        /// Its friction coefficient.
        friction: f64,
    },
    /// The block Gauss-Seidel iteration over simultaneous contacts did not
    /// reach its tolerance.
    #[error(
        "simultaneous impact of {contacts} contacts: not converged after {iterations} sweeps (relative residual {residual:e})"
    )]
    NotConverged {
        /// Number of contacts in the impact set.
        contacts: usize,
        /// Sweeps done.
        iterations: usize,
        /// Relative fixed-point residual reached.
        residual: f64,
    },
    /// Simultaneous contacts with different coefficients of restitution: the
    /// impulse scaling rule (and its energy bound) needs one coefficient per
    /// impact.
    #[error(
        "simultaneous contacts with restitutions {first} and {other}: one coefficient per impact is needed"
    )]
    MixedRestitution {
        /// The first contact's coefficient.
        first: f64,
        /// A differing one.
        other: f64,
    },
}
