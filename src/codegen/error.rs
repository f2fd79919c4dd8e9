//! Why code cannot be generated for a model.

use thiserror::Error as ThisError;

/// A model, or a request, the code generator cannot honour; each names the
/// item at fault.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum CodegenError {
    /// A joint's prescribed motion has no closed form
    /// ([`PrescribedMotion::closed_form`](crate::motion::PrescribedMotion::closed_form)
    /// is `None`: a user closure, say).
    #[error(
        "joint `{joint}`: its prescribed motion {motion} has no closed form to generate code from (PrescribedMotion::closed_form)"
    )]
    UnsupportedMotion {
        /// The joint.
        joint: String,
        /// The motion's `Debug` form.
        motion: String,
    },
    /// A force element has no closed form
    /// ([`ForceElement::closed_form`](crate::ForceElement::closed_form) is
    /// `None`), or its closed form does not fit the model.
    #[error("force element {index} ({element}): {reason}")]
    UnsupportedForceElement {
        /// Its index in the model's force elements.
        index: usize,
        /// The element's `Debug` form.
        element: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// Generated code that was made for another model than the one given
    /// (a built-in model's shipped module and a robot with other
    /// parameters).
    #[error("the generated code of the {model} does not fit this model: {reason}")]
    ModelMismatch {
        /// The model.
        model: String,
        /// What differs, and what to do.
        reason: &'static str,
    },
    /// A name for the generated items that is not an identifier of both
    /// Rust and C (ASCII letters, digits and `_`, not starting with a digit,
    /// not a keyword).
    #[error("`{name}` cannot name generated code: {reason}")]
    InvalidName {
        /// The name given.
        name: String,
        /// What is wrong with it.
        reason: &'static str,
    },
}
