#![doc = include_str!("../README.md")]
//!
//! ## Layout, and where the next capabilities go
//!
//! Behind the public modules above, crate-private parts, one concept per
//! file:
//!
//! - `model/`: the immutable description; `model/topology.rs` holds the
//!   tree's tables (parent array, depth-first order, subtree ranges, the
//!   prescribed joints), built once by [`ModelBuilder::build`]; the model
//!   layer's errors ([`BuildError`], [`EvalError`]); `model/view.rs` the
//!   [`Kinematics`] view that force elements take and the kinematics
//!   stage's output it reads. The model imports nothing of the evaluation.
//!   `model/joint/` is the joint room: one file per kind (motion subspace,
//!   across-joint bias, neutral, normalize, dq/dt, retraction, labels) and
//!   one static `match` per operation in its `mod.rs`, so a new kind is one
//!   file and a line in each `match` (see [`model::joint`]).
//! - `algorithms/`: the evaluation. The passes, one per file (kinematics,
//!   dq/dt, applied forces, Kane's equations with the mass matrix, the O(n)
//!   articulated-body recursion `aba.rs`, body accelerations, drive forces,
//!   the O(n) recursive Newton-Euler inverse dynamics `rnea.rs`),
//!   each writing its own [`Workspace`] group; `pipeline.rs` the stages as
//!   functions of (model, workspace), which `facade.rs`, the single
//!   `impl Model` of the evaluation entry points ([`Model::kinematics`],
//!   [`Model::udot`], [`Model::dynamics`], ...), the frames and Jacobians
//!   read from the kinematics stage (`jacobians.rs`) and the centroidal
//!   quantities (`centroidal.rs`), and the constrained
//!   equations sequence; [`ForwardDynamics`] chooses between the two du/dt
//!   paths.
//! - `math/`: spatial algebra, the articulated-body inertia, the dense
//!   Cholesky kernels, the tree-sparse `LᵀDL` (`ltdl.rs`) and the small
//!   row-major Cholesky and LU kernels of the constraint equations
//!   (`dense.rs`), one pivot rule per kind of kernel, and the inlined sine
//!   and cosine within 1 ulp (`trig.rs`, public as
//!   [`codegen::sin_cos`]) that joint rotations, planar joints,
//!   sinusoidal motions and generated code share; no bodies.
//!
//! The imports run one way (`python3 scripts/import_graph.py` prints the
//! graph of the top-level modules and finds no cycle): `math`, `motion`,
//! `ode` (the crate `kane-ode`) at the bottom; `model`; the evaluation (`workspace`, `algorithms`)
//! and the views (`kinematics`, `equations`, `inverse_dynamics`, `diagnostics`); `error`, the
//! join; then `constraints`, `linearize`, `urdf`, `visual` and `models`,
//! which return the join.
//! - `crates/kane-ode/`: the ODE layer, its own crate of the cargo workspace
//!   (re-exported as [`ode`]); it cannot import the multibody code, so the
//!   dependency runs one way.
//!
//! Where each capability lives, and where its next steps go:
//!
//! | capability | place |
//! |---|---|
//! | O(n) articulated-body forward dynamics | `algorithms/aba.rs`, with its own workspace group (no dense nu x nu storage) |
//! | inverse dynamics, generalized gravity | `algorithms/rnea.rs` (recursive Newton-Euler, its own O(n) workspace group), the view [`InverseDynamics`] in [`inverse_dynamics`] |
//! | exact derivatives of the dynamics | `algorithms/derivatives/` (the all-columns sweep of the analytical derivatives in `sweep.rs`, the tangent-linear recursive Newton-Euler pass, its reference, in `tangent.rs`, the explicit time column ∂/∂t along the prescribed motion in `time.rs`, the chain rule to raw coordinates and the linearization's chart in `chart.rs`; the constrained linearization through the dependent coordinates and speeds is in `constraints/linearization.rs`, a consumer of both), the buffers and equations in [`derivatives`] ([`DynamicsDerivatives`], [`JacobianMethod`]), the force elements' part in `model/force_derivatives.rs` ([`ForceDerivatives`]); used by [`MultibodySystem::with_jacobian`] and [`linearize::Linearizer::jacobian`] |
//! | tree-sparse `LᵀDL` of M | `math/ltdl.rs`, walking the speeds' parent array |
//! | constraints (loop closures, rolling) | [`constraints`]: the [`Constraint`](constraints::Constraint) trait and a [`ConstraintSet`](constraints::ConstraintSet) bound to a model, one file per constraint kind, Kane's dependent speeds, assembly, the ODE adapter; the rows' exact derivatives for the exact linearization in `constraints/tangents.rs` ([`RowTangents`](constraints::RowTangents)) |
//! | linearization (A, B about an operating point) | [`linearize`], a consumer of the equations |
//! | gravity models | [`gravity`] (central gravity, gravity gradient, J2); higher zonal harmonics and third bodies go beside it, and it can move to `forces/` with `model/force.rs` |
//! | free-floating tools | [`free_floating`] (generalized Jacobian) |
//! | frames, Jacobians, centroidal quantities | `model/frame.rs` (named frames fixed in bodies, [`model::FrameId`], [`kinematics::FrameRef`], [`kinematics::Components`]); `algorithms/jacobians.rs` (the `Kinematics::frame_*` methods: pose, `6 x nu` Jacobian, velocity, bias acceleration and prescribed parts, O(depth) from the kinematics stage); `algorithms/centroidal.rs` ([`Model::centroidal_momentum_matrix`], [`Model::center_of_mass_jacobian`], O(n) from the composite inertias). Inverse dynamics and the generalized gravity vector go beside them |
//! | URDF import | `urdf/` (`kane::urdf`, one file per concern), behind the default cargo feature `urdf` |
//! | errors | by layer: [`BuildError`] (describing a model) and [`EvalError`] (evaluating it) in `model/`, [`OdeError`](ode::OdeError) in the crate `kane-ode`; [`error`] joins them in [`Error`] with `From`, beside the errors of the layers that return the join ([`ConstraintError`](constraints::ConstraintError), `UrdfError`: `error/constraint.rs`, `error/urdf.rs`); a new layer adds its enum and one variant |
//! | steppers | [`ode`], the workspace crate `kane-ode` (`crates/kane-ode`, re-exported; it depends on nothing multibody, so the arrow runs one way): `Rk4`, `Dopri5` (alias `Rk45`), `Dop853`, `Ode45` (MATLAB's steps) on shared step control (`stepsize/`, one [`StepOptions`](ode::StepOptions) for every adaptive stepper) and typed tableaux (`tableaux/`, one file per method); the implicit `Radau5` (`steppers/radau5/`: Radau IIA, stiff systems, `OdeSystem::jacobian`) |
//! | batch runs | [`batch`]: workers pulling cases from a counter, one state per worker, outcomes by case index (deterministic at any thread count); rayon behind the default feature `parallel`; the space robot's sweepable case in [`models::space_robot`] |
//! | contact | [`contact`]: geometry per body (`geometry.rs`), the narrow phase per pair of shapes (`geometry_pairs.rs`), sweep and prune (`broad_phase.rs`), the Hunt–Crossley and regularized Coulomb laws (`compliant_laws.rs`) and the [`CompliantContact`](contact::CompliantContact) force element (`compliant.rs`, its evaluation in `compliant_pass.rs`); beside them the rigid impacts and joint limits: `impulse.rs` (the generalized impulse equations, restitution and friction), `impulse_solve.rs` (the impulse problem in contact coordinates, no bodies), `limits.rs` (spring-damper and impact limits), `events.rs` (the event-driven run on the ODE layer's terminal events); errors in `error/impact.rs` ([`ImpactError`](contact::ImpactError), joined as [`Error::Impact`]) |
//! | code generation | [`codegen`]: the expression graph of a tracing run (`expr.rs`, hash-consed, constants folded), the traced equations over a scalar type (`kernel.rs` on `real.rs`: the kinematics pass, Kane's equations over the tree, the unrolled tree-sparse `LᵀDL`), the model read as plain data (`plan.rs`, refusing what has no closed form), the Rust and C printers (`rust.rs`, `c.rs` on `printer.rs`), the checked entry points and ODE system of generated code (`equations.rs`); the space robot's generated module in `models/space_robot/generated.rs` (regenerated and compared by `tests/codegen`) |
//! | viewer | [`visual`], apart from the dynamics: a visual model keyed by [`BodyId`] (as Pinocchio keeps `GeometryModel` beside `Model`); [`Model`] holds no geometry; contact points and forces recorded per frame and drawn as arrows |
#![warn(missing_docs)]

mod algorithms;
pub mod attitude;
pub mod batch;
pub mod codegen;
pub mod constraints;
pub mod contact;
pub mod derivatives;
pub mod diagnostics;
pub mod equations;
pub mod error;
pub mod forward_dynamics;
pub mod free_floating;
pub mod gravity;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod linearize;
mod math;
pub mod model;
pub mod models;
pub mod motion;
/// The ODE layer: the crate `kane-ode` (no multibody dependency), re-exported
/// so that every path `kane::ode::...` names its item.
#[doc(inline)]
pub use kane_ode as ode;
mod spatial;
pub mod state;
pub mod system;
#[cfg(feature = "urdf")]
pub mod urdf;
pub mod visual;
pub mod workspace;

pub use derivatives::{DynamicsDerivatives, JacobianMethod};
pub use equations::{DriveForce, Dynamics};
pub use error::Error;
pub use forward_dynamics::ForwardDynamics;
pub use inverse_dynamics::InverseDynamics;
pub use kinematics::Kinematics;
pub use model::build_error::{BuildError, InertiaDefect};
pub use model::eval_error::EvalError;
pub use model::force::{
    BodyLoad, ForceAccumulator, ForceDerivatives, ForceForm, JointForce, SpringDamper,
    UniformGravity,
};
pub use model::{Body, BodyId, Drive, ForceElement, Joint, JointKind, Model, ModelBuilder, Parent};
pub use state::{JointOffsets, JointRef, State};
pub use system::MultibodySystem;
pub use workspace::Workspace;
