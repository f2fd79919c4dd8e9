//! The kinematics pass: poses, velocities, partial velocity and partial
//! angular velocity tables, and the velocity-product (bias) accelerations.
//!
//! For every body `k` and generalized speed `u_r`, Kane's partial angular
//! velocity `ω_r^k = ∂ω^k/∂u_r` and partial velocity of the mass centre
//! `v_r^k = ∂v^k/∂u_r` are such that
//!
//! ```text
//! ω^k = Σ_r ω_r^k u_r + ω_t^k,     v^k = Σ_r v_r^k u_r + v_t^k,
//! ```
//!
//! where the remainders `ω_t^k`, `v_t^k` come from prescribed joint motion.
//! Internally one motion vector per speed (the joint's motion subspace in
//! world components, referred to the computation origin O') serves every body
//! the speed moves: `ω_r^k` is its angular part and `v_r^k` follows by the
//! two-point formula; bodies the speed does not move have zero entries.

//!
//! The view is defined with the model (`model/view.rs`), since force
//! elements take it; the pass that fills it is the evaluation's.

pub use crate::model::view::Kinematics;
pub use crate::model::{Components, FrameId, FrameRef};
