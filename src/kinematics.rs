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
//! # Frames and their Jacobians
//!
//! A frame F ([`FrameRef`]: a model frame, a body frame or a body point)
//! fixed in body k, with origin `p` (relative to O') and orientation `R`
//! (frame to E), has the `6 x nu` Jacobian whose column r is, for a speed
//! that moves k (zero otherwise), with the partial twist `(ω_r, v_r)`,
//!
//! ```text
//! J_r = [ v_r + ω_r × p ; ω_r ]      (velocity of the origin, angular velocity)
//! [v_F; ω_F] = J u + [v_t + ω_t × p ; ω_t]                (prescribed part)
//! d/dt [v_F; ω_F] = J du/dt + b,   b = [a0 + α0 × p + ω × v_F ; α0]
//! ```
//!
//! with `(α0, a0)` the body's bias acceleration (du/dt = 0) and `ω` its
//! angular velocity; [`Components::Local`] rotates both halves by `Rᵀ`.
//! See [`Kinematics::frame_jacobian`] and the other `frame_*` methods.
//!
//! The view is defined with the model (`model/view.rs`), since force
//! elements take it; the pass that fills it is the evaluation's.

pub use crate::model::view::Kinematics;
pub use crate::model::{Components, FrameId, FrameRef};
