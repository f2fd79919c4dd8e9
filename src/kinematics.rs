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
//! # The computation frame (free-floating roots)
//! Every position is measured from the computation origin O' (body 0's
//! frame origin), so that bodies far from the inertial origin keep their
//! digits. When body 0 is on a free joint to the ground (a satellite, a
//! floating base), the dynamics are also evaluated in a frame that
//! translates with that joint: its velocity `v_f` (the joint's translation
//! rate, [`Kinematics::computation_frame_velocity`]) is taken out of the twists of body
//! 0's subtree, which then hold only the motion relative to the frame, and
//! the velocity-product (bias) terms are formed from those. Kane's equations
//! are unchanged by such a Galilean shift when no force depends on velocity,
//! and at orbital speed it keeps every velocity product small: formed from
//! the absolute 7.5 km/s twists they carried `m |v| |ω| ρ ε` of round-off,
//! 1e-9 of a satellite's angular acceleration with its origin 0.2 m off its
//! mass centre. du/dt does not depend on the root's translation rate at all
//! (bit for bit). The views ([`Kinematics::velocity`], momenta, energies)
//! report absolute velocities, and force elements see them; other trees on
//! the ground are evaluated in E. For the same reason
//! [`CentralGravity`](crate::gravity::CentralGravity) takes its field on
//! body 0's subtree relative to the frame falling with O' (see
//! [`gravity`](crate::gravity)).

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
