//! Step-size control shared by the adaptive steppers: tolerances and the
//! error norm, the step-size controller, the initial step, and the rule that
//! lands the last step on `t_end`. Nothing here depends on a particular
//! Runge–Kutta method; a method supplies its error estimate and its order.

mod controller;
mod initial_step;
mod landing;
mod tolerances;

pub use controller::PiController;
pub use landing::Landing;
pub use tolerances::{AbsTol, Tolerances};

pub(crate) use controller::PiState;
pub(crate) use initial_step::hairer_initial_step;
pub(crate) use tolerances::Weights;
