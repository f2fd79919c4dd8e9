//! The evaluation: crate-private passes over the tree, one algorithm per
//! file, sequenced as stages of (model, workspace) in [`pipeline`], behind
//! the single `impl Model` facade in [`facade`]. Each pass reads
//! the model and the results of the passes before it, and writes its own
//! workspace buffers:
//!
//! - [`kinematics`]: the forward pass (poses, twists, partial twists, bias
//!   accelerations);
//! - [`qdot`]: the kinematic differential equations dq/dt;
//! - [`applied_forces`]: the force elements' wrenches and joint forces;
//! - [`kane`]: Kane's equations (composite inertias, F_r, C_r, the mass
//!   matrix) and the solve for du/dt;
//! - [`accelerations`]: body accelerations at the solved du/dt;
//! - [`drive_forces`]: inverse dynamics of the prescribed joints.
//! - [`rnea`]: the recursive Newton-Euler inverse dynamics, τ in O(n) at a
//!   given du/dt.
//!
//! - [`aba`]: the articulated-body recursion, du/dt in O(n) without a mass
//!   matrix;
//! - [`jacobians`]: frames at a state (pose, `6 x nu` Jacobian, velocity,
//!   bias acceleration and their prescribed-motion parts), O(depth) per
//!   frame from the kinematics stage;
//! - [`centroidal`]: centre of mass, its Jacobian, the centroidal momentum
//!   matrix and its bias, O(n).
//! - [`derivatives`]: exact derivatives of τ and du/dt (a tangent-linear
//!   recursive Newton-Euler pass, O(n) per direction).

pub(crate) mod aba;
pub(crate) mod accelerations;
pub(crate) mod applied_forces;
pub(crate) mod centroidal;
pub(crate) mod derivatives;
pub(crate) mod drive_forces;
mod facade;
pub(crate) mod free_root;
pub(crate) mod jacobians;
pub(crate) mod kane;
pub(crate) mod kinematics;
pub(crate) mod pipeline;
pub(crate) mod qdot;
pub(crate) mod rnea;
