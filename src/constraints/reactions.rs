//! The force and torque a constraint exerts, from its multipliers.
//!
//! With `M du/dt = F − C + Aᵀ λ`, the generalized constraint force of row
//! `i` is `A_ir λ_i`. A row `e · v^P` of a body point is the generalized
//! force of the force `λ_i e` applied at `P`; a row `e · ω^k` that of the
//! torque `λ_i e` on the body. So the multipliers of a built-in constraint
//! add up to one force at one point and one torque on its first body (and
//! their opposites on the second body, if any).

use nalgebra::Vector3;

use crate::model::BodyId;

/// The force and torque a constraint exerts on its first body: the closure's
/// body `a`, or the rolling wheel (the ground's contact force on it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    /// The body acted on.
    pub body: BodyId,
    /// Absolute position of the point of application of `force`, m.
    pub point: Vector3<f64>,
    /// The force, N, E components. The second body of a closure receives
    /// its opposite at the same point.
    pub force: Vector3<f64>,
    /// The torque (couple), N m, E components (zero for ball closures and
    /// rolling contacts).
    pub torque: Vector3<f64>,
}
