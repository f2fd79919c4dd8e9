//! Step-size control shared by the adaptive steppers: tolerances and the
//! error norm, the step-size bounds ([`StepOptions`]), the step-size
//! controller, the initial step, and the rule that lands the last step on
//! `t_end`. Nothing here depends on a particular
//! Runge–Kutta method; a method supplies its error estimate and its order.

mod controller;
mod initial_step;
mod landing;
mod step_options;
mod tolerances;

pub use controller::PiController;
pub use landing::Landing;
pub use step_options::StepOptions;
pub use tolerances::{AbsTol, Tolerances};

pub(crate) use controller::PiState;
pub(crate) use initial_step::hairer_initial_step;
pub(crate) use step_options::StepBounds;
pub(crate) use tolerances::Weights;

/// Serde form of a step-size bound whose "no bound" is `+∞`: written as
/// `null` (JSON has no infinities), read back as `+∞`.
#[cfg(feature = "serde")]
pub(crate) mod serde_unbounded {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(crate) fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        (*v != f64::INFINITY).then_some(*v).serialize(s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
