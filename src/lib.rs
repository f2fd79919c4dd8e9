#![doc = include_str!("../README.md")]
//!
//! ## Layout, and where the next capabilities go
//!
//! Behind the public modules above, crate-private parts, one concept per
//! file:
//!
//! - `model/`: the immutable description; `model/topology.rs` holds the
//!   tree's tables (parent array, depth-first order, subtree ranges, the
//!   prescribed joints), built once by [`ModelBuilder::build`];
//!   `model/evaluate.rs` is the single `impl Model` facade of the evaluation
//!   entry points ([`Model::kinematics`], [`Model::udot`], [`Model::dynamics`], ...).
//! - `algorithms/`: the passes, one per file (kinematics, dq/dt, applied
//!   forces, Kane's equations with the mass matrix, body accelerations,
//!   drive forces), each writing its own [`Workspace`] group.
//! - `math/`: spatial algebra and the dense Cholesky kernels; no bodies.
//!
//! Places for what comes next (none of these exists yet):
//!
//! | capability | place |
//! |---|---|
//! | O(n) articulated-body forward dynamics | `algorithms/aba.rs`, with its own workspace group (no dense nu x nu storage) |
//! | tree-sparse LTDL factorization of M | a file of its own in `math/`, walking the topology table |
//! | constraints (loop closures, rolling) | `constraints/`: a constraint trait and a set bound to a model |
//! | linearization (A, B about an operating point) | `linearize.rs`, a consumer of the equations |
//! | more gravity models (higher zonal harmonics, third bodies) | force elements beside [`gravity`] (central gravity, gravity gradient and J2 are there), which can move to `forces/gravity.rs` with `model/force.rs` |
//! | URDF import | `urdf.rs`, behind a cargo feature |
//! | new steppers (DOP853, Radau) | `ode/`, sharing the step control; the ODE layer is to depend on nothing multibody |
//! | viewer | apart from the dynamics: a visual model keyed by [`BodyId`] (as Pinocchio keeps `GeometryModel` beside `Model`), in a feature or a crate of its own; [`Model`] holds no geometry |
#![warn(missing_docs)]

mod algorithms;
pub mod attitude;
pub mod diagnostics;
pub mod equations;
pub mod error;
pub mod free_floating;
pub mod gravity;
pub mod kinematics;
mod math;
pub mod model;
pub mod models;
pub mod motion;
mod names;
pub mod ode;
mod spatial;
pub mod system;
#[cfg(feature = "urdf")]
pub mod urdf;
pub mod visual;
pub mod workspace;

pub use equations::Dynamics;
pub use error::{Error, InertiaDefect};
pub use kinematics::Kinematics;
pub use model::force::{BodyLoad, ForceAccumulator, JointForce, SpringDamper, UniformGravity};
pub use model::{Body, BodyId, Drive, ForceElement, Joint, JointKind, Model, ModelBuilder, Parent};
pub use system::MultibodySystem;
pub use workspace::Workspace;
