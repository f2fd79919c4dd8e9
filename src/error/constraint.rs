//! Errors of the constraint layer, each naming the constraint at fault.
//!
//! They reach users as [`Error::Constraint`](crate::Error::Constraint).

use thiserror::Error as ThisError;

/// What went wrong with a motion constraint.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum ConstraintError {
    /// A velocity-constraint row is (numerically) a combination of earlier
    /// rows, and its right-hand side agrees: the constraint adds nothing and
    /// must be dropped (e.g. the out-of-plane row of a ball closure on a
    /// planar linkage: use [`BallClosure::in_plane`](crate::constraints::BallClosure::in_plane)).
    #[error(
        "constraint `{constraint}`: row {row} is redundant (dependent on the other rows; relative pivot {pivot:e} at t = {t})"
    )]
    Redundant {
        /// Name of the constraint owning the row.
        constraint: String,
        /// Row index within that constraint.
        row: usize,
        /// The relative pivot found (below the rank tolerance).
        pivot: f64,
        /// Time of the evaluation.
        t: f64,
    },
    /// A velocity-constraint row is a combination of the others but its
    /// right-hand side disagrees: `A u + b = 0` has no solution.
    #[error(
        "constraint `{constraint}`: row {row} is inconsistent with the other rows (A u + b = 0 has no solution; residual {residual:e} at t = {t})"
    )]
    Inconsistent {
        /// Name of the constraint owning the row.
        constraint: String,
        /// Row index within that constraint.
        row: usize,
        /// The residual of the row once the others are satisfied.
        residual: f64,
        /// Time of the evaluation.
        t: f64,
    },
    /// The dependent speeds named by the user cannot be solved for: the
    /// constraint Jacobian restricted to them is singular.
    #[error(
        "constraint `{constraint}`: the Jacobian with respect to the named dependent speeds is singular (relative pivot {pivot:e} at t = {t})"
    )]
    SingularJacobian {
        /// Name of the constraint owning the row that failed.
        constraint: String,
        /// The relative pivot found.
        pivot: f64,
        /// Time of the evaluation.
        t: f64,
    },
    /// A constraint returned NaN or infinity (in a row of A, in b, in the
    /// acceleration bias or in its position error).
    #[error("constraint `{constraint}` returned a non-finite {what} at t = {t}")]
    NonFinite {
        /// Name of the constraint.
        constraint: String,
        /// `"Jacobian"`, `"velocity term b"`, `"acceleration bias"` or `"position error"`.
        what: &'static str,
        /// Time of the evaluation.
        t: f64,
    },
    /// A constraint cannot be evaluated at this configuration (a wheel lying
    /// flat on the ground has no contact point).
    #[error("constraint `{constraint}`: {reason}")]
    Degenerate {
        /// Name of the constraint.
        constraint: String,
        /// What is degenerate.
        reason: &'static str,
    },
    /// A state violates the constraints by more than the tolerance.
    #[error(
        "constraint `{constraint}`: the {level} residual {residual:e} exceeds the tolerance {tolerance:e}"
    )]
    Violated {
        /// Name of the constraint with the largest residual.
        constraint: String,
        /// `"position"` or `"velocity"`.
        level: &'static str,
        /// Its largest residual (absolute, in the row's units).
        residual: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Newton's method on the position constraints did not converge.
    #[error(
        "assembly did not converge in {iterations} iterations: constraint `{constraint}` keeps a position residual {residual:e}"
    )]
    AssemblyFailed {
        /// Name of the constraint with the largest remaining residual.
        constraint: String,
        /// The residual left.
        residual: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// The mass matrix reduced to the independent speeds, `Nᵀ M N`, is not
    /// positive definite.
    #[error(
        "the constrained mass matrix is not positive definite at independent speed {index} (`{speed}`): pivot {pivot:e}"
    )]
    ReducedMassNotPositiveDefinite {
        /// Position among the independent speeds.
        index: usize,
        /// Name of that speed.
        speed: String,
        /// The pivot found.
        pivot: f64,
    },
    /// A constraint was given a body or speed that is not in the model, or
    /// an invalid parameter (a zero axis, a negative radius).
    #[error("constraint `{constraint}`: {reason}")]
    InvalidDefinition {
        /// Name of the constraint.
        constraint: String,
        /// What is wrong.
        reason: String,
    },
    /// A constraint set, its workspace and a model do not belong together.
    #[error("the constraint workspace or set was built for another model or constraint set")]
    Mismatch,
    /// The requested dependent (or independent) speeds are not a valid
    /// choice: wrong count, repeated or out of range.
    #[error("invalid choice of {what}: {reason}")]
    InvalidSplit {
        /// `"dependent speeds"`, `"independent coordinates"`, ...
        what: &'static str,
        /// What is wrong.
        reason: String,
    },
}
