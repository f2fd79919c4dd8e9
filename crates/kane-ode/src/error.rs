//! The ODE layer's error type.
//!
//! [`OdeError`] knows nothing of multibody models. A system's own failure
//! (for example a multibody evaluation error) travels inside
//! [`OdeError::System`]; the crate's `kane::Error` converts both ways and
//! unwraps it again, so users of a multibody system see the original error.

use std::sync::Arc;

use thiserror::Error as ThisError;

/// An error of the system being integrated (the right-hand side, or a
/// post-step hook), carried through the ODE layer unchanged.
///
/// It is shared (`Arc`) rather than boxed so that [`OdeError`] stays `Clone`,
/// as the crate's error type is; it is allocated only when an error occurs.
/// Two `SystemError`s compare equal when they are the same error (one
/// allocation, as after a clone): arbitrary error types cannot be compared.
#[derive(Debug, Clone)]
pub struct SystemError(Arc<dyn std::error::Error + Send + Sync + 'static>);

impl SystemError {
    /// Wraps `err`.
    pub fn new<E: std::error::Error + Send + Sync + 'static>(err: E) -> Self {
        SystemError(Arc::new(err))
    }

    /// The error, if it is of type `E`.
    pub fn downcast_ref<E: std::error::Error + 'static>(&self) -> Option<&E> {
        self.0.downcast_ref::<E>()
    }

    /// The wrapped error.
    pub fn get(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        &*self.0
    }
}

impl PartialEq for SystemError {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl std::error::Error for SystemError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

impl std::fmt::Display for SystemError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// The error type of the ODE layer ([`Integrator`](super::Integrator), the
/// steppers, [`DenseOutput`](super::DenseOutput)).
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum OdeError {
    /// The system's own failure (its right-hand side or the post-step hook),
    /// passed through.
    #[error(transparent)]
    System(SystemError),
    /// A state vector, a per-component tolerance or an output buffer has the
    /// wrong length.
    #[error("`{what}` has length {found}, expected {expected}")]
    StateLength {
        /// Which vector (`"y0"`, `"y"`, `"atol"`, `"dense output"`, ...).
        what: &'static str,
        /// The length the system or stepper needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// The initial state holds NaN or an infinity.
    #[error("`{what}`[{index}] is not finite ({value})")]
    NonFiniteState {
        /// Which vector (`"y0"`).
        what: &'static str,
        /// Index of the first non-finite entry.
        index: usize,
        /// The value found there.
        value: f64,
    },
    /// The post-step hook left a NaN or an infinity in the state.
    #[error("the post-step hook at t = {t} left y[{index}] = {value}, which is not finite")]
    NonFiniteAfterHook {
        /// Time of the step end where the hook ran.
        t: f64,
        /// Index of the first non-finite component.
        index: usize,
        /// The value found there.
        value: f64,
    },
    /// A tolerance is out of its range: `rtol` must be finite, positive and
    /// below 1; each `atol` must be finite and positive.
    #[error("tolerance `{name}`[{index}] = {value} is invalid: {reason}")]
    InvalidTolerance {
        /// `"rtol"` or `"atol"`.
        name: &'static str,
        /// Component index (0 for a scalar tolerance).
        index: usize,
        /// The value given.
        value: f64,
        /// What the tolerance must satisfy.
        reason: &'static str,
    },
    /// A step-size controller parameter is out of its range.
    #[error("step-size controller: parameter `{name}` = {value} is invalid: {reason}")]
    InvalidController {
        /// The parameter (`"safety"`, `"fac_min"`, `"fac_max"`, `"beta"`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// The contraction rate of
    /// [`JacobianRefresh::WhenSlow`](crate::JacobianRefresh::WhenSlow) is
    /// negative, NaN or infinite.
    #[error("Radau5's Jacobian refresh rate {rate} is invalid: it must be finite and non-negative")]
    InvalidJacobianRefresh {
        /// The rate given.
        rate: f64,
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
    /// (`h_min`, or the round-off floor of the stepper).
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
    /// Output at requested times, event location or a kept dense output was
    /// asked of a stepper that has no dense output.
    #[error(
        "the stepper has no dense output, which output at requested times, events and a kept dense output need"
    )]
    DenseOutputUnavailable,
    /// A kept dense output ([`DenseOutput`](super::DenseOutput)) was
    /// evaluated outside the span it covers.
    #[error("t = {t} is outside the span [{t_start}, {t_end}] of the dense output")]
    OutsideDenseSpan {
        /// The time asked for.
        t: f64,
        /// Start of the span covered.
        t_start: f64,
        /// End of the span covered.
        t_end: f64,
    },
    /// A fixed step (of [`Rk4`](super::Rk4)) is too small to resolve on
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
    /// Uniform output ([`Output::Interval`](super::Output::Interval))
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
    /// Buffers for this state dimension (of a stepper, or of a kept dense
    /// output) cannot be allocated: the size overflows, or the allocator
    /// refused.
    #[error("cannot allocate the buffers of {what} for a state of dimension {dim}")]
    DimensionTooLarge {
        /// Which stepper or store.
        what: &'static str,
        /// The dimension given.
        dim: usize,
    },
    /// The simplified Newton iteration of an implicit stepper
    /// ([`Radau5`](super::Radau5)) did not converge, even with a fresh
    /// Jacobian, while the step size was halved down to the minimum.
    #[error(
        "the Newton iteration did not converge at t = {t}: step size {h} reached the minimum {h_min}"
    )]
    NewtonFailure {
        /// Time at which the step was attempted.
        t: f64,
        /// The last step size tried (signed).
        h: f64,
        /// The minimum in force there.
        h_min: f64,
    },
    /// The iteration matrix of an implicit stepper (γ/h·I − J, real or
    /// complex) was singular to working precision (a zero or non-finite
    /// pivot) in several consecutive attempts with halved step sizes.
    #[error(
        "the {which} iteration matrix is singular at t = {t} with step size {h} (after {attempts} attempts)"
    )]
    SingularIterationMatrix {
        /// `"real"` or `"complex"`.
        which: &'static str,
        /// Time at which the step was attempted.
        t: f64,
        /// The last step size tried (signed).
        h: f64,
        /// Consecutive singular attempts.
        attempts: usize,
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

impl OdeError {
    /// Wraps a system's own error as [`OdeError::System`].
    pub fn system<E: std::error::Error + Send + Sync + 'static>(err: E) -> Self {
        OdeError::System(SystemError::new(err))
    }
}
