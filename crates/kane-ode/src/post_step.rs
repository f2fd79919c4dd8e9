//! What the post-step hook asks of the driver.

/// What the post-step hook asks of the driver.
///
/// The variants differ in what the driver assumes about the state `y` the
/// hook was given and about the derivative f(t, y) the stepper cached at the
/// step end (the FSAL derivative of [`Dopri5`](super::Dopri5) and
/// [`Rk4`](super::Rk4)):
///
/// | variant      | `y`       | f(t, y)   | events re-evaluated | [`Stepper::state_modified`](super::Stepper::state_modified) |
/// |--------------|-----------|-----------|------|-----|
/// | `Continue`   | untouched | unchanged | no   | no  |
/// | `Modified`   | changed   | changed   | yes  | yes (one extra f evaluation for the built-in steppers) |
/// | `Projected`  | changed   | unchanged | yes  | no  |
///
/// Whatever the hook returns, the driver checks that it left the state
/// finite: a NaN or an infinity is an
/// [`OdeError::NonFiniteAfterHook`](super::OdeError::NonFiniteAfterHook)
/// naming the time and the component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PostStep {
    /// The state was left untouched; go on. (A hook that did change it must
    /// not return this: the change would escape the event functions and the
    /// stepper's cache.)
    Continue,
    /// The state was changed in any way; the stepper recomputes what it
    /// cached from the old state (the FSAL derivative: one more evaluation
    /// of f per call), the event functions are re-evaluated on the new
    /// state, and the integration goes on.
    Modified,
    /// The state was changed in a way that leaves f(t, y) unchanged (for
    /// example renormalizing quaternions when f depends on q only through
    /// q/|q|): as for [`Modified`](Self::Modified) the driver re-evaluates
    /// the event functions on it, but the cached derivative stays valid and
    /// is not recomputed (no
    /// [`Stepper::state_modified`](super::Stepper::state_modified), no extra
    /// evaluation of f).
    ///
    /// The driver cannot check the promise: if f does change, the next step
    /// starts from a stale derivative (an O(h) error in its first stage,
    /// which for [`Dopri5`](super::Dopri5) also shows in the error estimate).
    /// Equality up to round-off, as after a renormalization, is fine.
    Projected,
    /// Stop the integration here, with the state as the hook left it.
    Stop,
}
