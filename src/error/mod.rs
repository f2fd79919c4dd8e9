//! The crate's errors, by layer, and [`Error`], their join.
//!
//! Each layer has its own error type, and each variant carries the data a
//! user needs to find what is wrong: the body or joint by name, the index of
//! the offending value, the value itself.
//!
//! | layer | type | returned by |
//! |---|---|---|
//! | describing a model | [`BuildError`] | the [`Body`](crate::Body) and force-element constructors, [`ModelBuilder::add_body`](crate::ModelBuilder::add_body), [`ModelBuilder::build`](crate::ModelBuilder::build) |
//! | evaluating and querying a built model | [`EvalError`] | [`Model`](crate::Model)'s evaluations and queries, [`Workspace::try_new`](crate::Workspace::try_new), [`State`](crate::State), the [`Kinematics`](crate::Kinematics) and [`Dynamics`](crate::Dynamics) views, diagnostics, [`ForceElement`](crate::ForceElement)s, [`MultibodySystem`](crate::MultibodySystem)'s evaluations, the free-floating tools |
//! | the ODE layer | [`OdeError`] | [`ode`](crate::ode) (it depends on nothing multibody) |
//! | constraints | [`ConstraintError`](crate::constraints::ConstraintError) | inside [`Error::Constraint`] |
//! | URDF import (feature `urdf`) | `kane::urdf::UrdfError` | inside `Error::Urdf` |
//! | batch runs | [`BatchError`](crate::batch::BatchError) (a batch that cannot start) | inside [`Error::Batch`] |
//! | rigid impacts, joint limits | [`ImpactError`](crate::contact::ImpactError) | inside [`Error::Impact`] |
//! | code generation | [`CodegenError`](crate::codegen::CodegenError) | [`codegen::generate`](crate::codegen::generate), inside [`Error::Codegen`] |
//!
//! Functions that span layers (the built-in models' constructors, which
//! build from parameters and evaluate; URDF import; constraint sets and
//! systems; linearization; simulations) return [`Error`], the join of all of
//! them: `?` converts every layer's error into it.
//!
//! A variant exists in two layers where both raise it, and the layer is the
//! one of the function that raises it: [`BuildError::ForeignBody`] for a
//! parent id of another builder given to `add_body`,
//! [`EvalError::ForeignBody`] for an id of another model given to a built
//! model; [`BuildError::InvalidParameter`] for a parameter of a model's
//! description (a body's dimensions, a joint's placement, a gravity field's
//! μ, a built-in model's parameters), [`EvalError::InvalidParameter`] for
//! one given when evaluating (a linearization step, an assembly tolerance, a
//! joint force on a joint kind that takes none, a free-floating system's
//! structure).
//!
//! Matching: `Err(kane::BuildError::InvalidMass { .. })` on a builder-side
//! result, `Err(kane::Error::Build(kane::BuildError::InvalidMass { .. }))`
//! on a result of [`Error`]. An [`Error`] compares equal to the layer error
//! it carries (`Error::Eval(e) == e`).
//!
//! ```
//! use kane::{Body, BuildError, Error};
//! let err = Body::point_mass("probe", -1.0).unwrap_err();
//! assert!(matches!(err, BuildError::InvalidMass { .. }));
//! // Joined, it keeps its variant, its data and its message.
//! let joined = Error::from(err.clone());
//! assert!(matches!(joined, Error::Build(BuildError::InvalidMass { .. })));
//! assert_eq!(joined, err);
//! assert_eq!(joined.to_string(), "body `probe`: mass must be finite and positive, got -1");
//! ```

use thiserror::Error as ThisError;

pub(crate) mod batch;
pub(crate) mod constraint;
pub(crate) mod impact;
#[cfg(feature = "urdf")]
pub(crate) mod urdf;

pub use crate::model::build_error::{BuildError, InertiaDefect};
pub use crate::model::eval_error::EvalError;
use crate::ode::OdeError;

/// The join of the crate's errors: what functions spanning several layers
/// return (see the [module docs](self)). Its `Display` is the layer error's.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum Error {
    /// A model's description is invalid (see [`BuildError`]).
    #[error(transparent)]
    Build(#[from] BuildError),
    /// Evaluating or querying a built model failed (see [`EvalError`]).
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// A motion constraint failed (see [`ConstraintError`](crate::constraints::ConstraintError)).
    #[error(transparent)]
    Constraint(#[from] constraint::ConstraintError),
    /// A URDF robot description cannot be loaded (the element at fault is
    /// named in the [`UrdfError`](crate::urdf::UrdfError)).
    #[cfg(feature = "urdf")]
    #[error(transparent)]
    Urdf(#[from] urdf::UrdfError),
    /// An error of the ODE layer (tolerances, step sizes, output requests,
    /// non-finite derivatives, ...): see [`OdeError`].
    ///
    /// A multibody error raised inside an integration is not wrapped here:
    /// it comes back as itself ([`Error::Eval`], ...).
    #[error(transparent)]
    Ode(OdeError),
    /// A batch that cannot start (see [`BatchError`](crate::batch::BatchError));
    /// the failures of its cases are in their outcomes, not here.
    #[error(transparent)]
    Batch(#[from] batch::BatchError),
    /// A rigid impact, a joint limit or an event-driven run with impacts
    /// failed (see [`ImpactError`](crate::contact::ImpactError)).
    #[error(transparent)]
    Impact(#[from] impact::ImpactError),
    /// Code cannot be generated for a model (see
    /// [`CodegenError`](crate::codegen::CodegenError)).
    #[error(transparent)]
    Codegen(#[from] crate::codegen::CodegenError),
}

/// Converts back from the ODE layer: a crate error that travelled through it
/// as [`OdeError::System`] (an [`EvalError`], a [`BuildError`] or an
/// [`Error`]) is unwrapped to itself, so users of
/// [`MultibodySystem`](crate::MultibodySystem) see the original error; every
/// other ODE error becomes [`Error::Ode`].
impl From<OdeError> for Error {
    fn from(err: OdeError) -> Self {
        if let OdeError::System(inner) = &err {
            if let Some(e) = inner.downcast_ref::<EvalError>() {
                return Error::Eval(e.clone());
            }
            if let Some(e) = inner.downcast_ref::<BuildError>() {
                return Error::Build(e.clone());
            }
            if let Some(e) = inner.downcast_ref::<Error>() {
                return e.clone();
            }
        }
        Error::Ode(err)
    }
}

/// Carries a crate error through the ODE layer (from a right-hand side or a
/// post-step hook, with `?`): [`Error::Ode`] is unwrapped, a layer error
/// travels as itself ([`EvalError`], [`BuildError`]), anything else as the
/// [`Error`], inside [`OdeError::System`]; `From<OdeError> for Error` unwraps
/// it again.
impl From<Error> for OdeError {
    fn from(err: Error) -> Self {
        match err {
            Error::Ode(e) => e,
            Error::Eval(e) => e.into(),
            Error::Build(e) => e.into(),
            other => OdeError::system(other),
        }
    }
}

/// An evaluation error raised in a right-hand side (as
/// [`MultibodySystem`](crate::MultibodySystem)'s) travels as
/// [`OdeError::System`], and is downcast with
/// `OdeError::System(s) => s.downcast_ref::<EvalError>()`.
impl From<EvalError> for OdeError {
    fn from(err: EvalError) -> Self {
        OdeError::system(err)
    }
}

/// A build error raised inside an integration (a hook that rebuilds a
/// model) travels as [`OdeError::System`].
impl From<BuildError> for OdeError {
    fn from(err: BuildError) -> Self {
        OdeError::system(err)
    }
}

impl PartialEq<EvalError> for Error {
    fn eq(&self, other: &EvalError) -> bool {
        matches!(self, Error::Eval(e) if e == other)
    }
}

impl PartialEq<Error> for EvalError {
    fn eq(&self, other: &Error) -> bool {
        other == self
    }
}

impl PartialEq<BuildError> for Error {
    fn eq(&self, other: &BuildError) -> bool {
        matches!(self, Error::Build(e) if e == other)
    }
}

impl PartialEq<Error> for BuildError {
    fn eq(&self, other: &Error) -> bool {
        other == self
    }
}
