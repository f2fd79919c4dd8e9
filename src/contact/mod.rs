//! Contact: geometry per body, broad phase, compliant contact with friction
//! as a force element, rigid impacts by the generalized impulse equations,
//! and joint limits.
//!
//! | concept | file | items |
//! |---|---|---|
//! | shapes placed on bodies or the ground | `geometry.rs` | [`Shape`], [`ContactGeometry`] |
//! | contact points of a pair (narrow phase) | `geometry_pairs.rs` | [`unsupported`] |
//! | broad phase (sweep and prune) | `broad_phase.rs` | |
//! | normal and friction laws | `compliant_laws.rs` | [`HuntCrossley`], [`RegularizedCoulomb`] |
//! | the force element and its reports | `compliant.rs`, `compliant_pass.rs` | [`CompliantContact`], [`ContactReport`], [`ContactOptions`] |
//! | the impulsive jump `M Δu = Σ Jᵀ P` with restitution and Coulomb friction | `impulse.rs` | [`UnilateralContact`], [`ImpactLaw`], [`apply_impact`] |
//! | the impulse problem in contact coordinates (one contact exactly, several by block Gauss-Seidel) | `impulse_solve.rs` | |
//! | joint limits: spring-damper or impact | `limits.rs` | [`JointLimit`], [`LimitEnforcement`], [`JointLimitSpring`], [`install_joint_limits`] |
//! | the event-driven run (touchdown as a terminal ODE event, jump, continue) and its Zeno rule | `events.rs` | [`simulate_with_impacts`] |
//!
//! # Compliant contact
//!
//! Each contact between geometries A and B has a point `p`, a unit normal
//! `n` from B into A and a penetration `δ > 0`; the relative velocity of
//! A's material point at `p` with respect to B's, `v = v_A(p) − v_B(p)`,
//! splits into the penetration rate `δ̇ = −v·n` and the slip
//! `v_t = v − (v·n) n`. The force on A at `p` is
//!
//! ```text
//! f = f_n n + f_t,   f_n = max(0, k δⁿ (1 + c δ̇)),   f_t = −μ f_n v_t / √(|v_t|² + v_s²)
//! ```
//!
//! and B receives `−f` at the same point. Parameters and units: stiffness
//! `k` (N/mⁿ), exponent `n` (≥ 1), dissipation `c` (s/m), friction
//! coefficient `μ`, transition speed `v_s` (m/s); see [`HuntCrossley`] for
//! the restitution the dissipation gives and [`RegularizedCoulomb`] for the
//! errors the regularization makes against Coulomb's law.
//!
//! Contacts found for each pair of shapes:
//!
//! | pair | contacts |
//! |---|---|
//! | sphere–half-space | 1: the sphere's lowest point along the normal |
//! | capsule–half-space | 0 to 2: each end sphere of the capsule |
//! | box–half-space | 0 to 8: each corner below the plane |
//! | sphere–sphere | 1, along the line of centres (coincident centres: along +z of E) |
//! | sphere–capsule, capsule–capsule | 1, between the closest points of the axis segments |
//! | sphere–box | 1, at the box point closest to the centre (centre inside: the nearest face) |
//! | box–box, box–capsule | none: listed by [`CompliantContact::unsupported_pairs`] |
//!
//! The point is the midpoint of the two deepest points, as Drake's point
//! contact places it.
//!
//! # Which integrator
//!
//! Contact makes the equations stiff: the normal direction has the natural
//! frequency `ω = √(n k δⁿ⁻¹ / m)` and the slip, below `v_s`, the rate
//! `μ f_n / (m v_s)`. [`Radau5`](crate::ode::Radau5) takes steps set by
//! the accuracy asked, whatever the stiffness (the tests integrate a ball
//! at `k = 10⁹ N/m^1.5`). The explicit steppers ([`Dopri5`](crate::ode::Dopri5),
//! [`Dop853`](crate::ode::Dop853)) work when both rates stay moderate: as a
//! guide, `k` up to about `10⁶–10⁸ N/mⁿ` for kilogram bodies and
//! `v_s ≥ 10⁻³ m/s` (the examples' values, rtol 1e-8), where the step
//! control settles to `h ≈ 1/ω` during contact by itself.

mod broad_phase;
mod compliant;
mod compliant_laws;
mod compliant_pass;
pub mod events;
mod geometry;
mod geometry_pairs;
pub mod impulse;
mod impulse_solve;
pub mod limits;

pub use crate::error::impact::ImpactError;
pub use compliant::{CompliantContact, ContactOptions, ContactReport};
pub use compliant_laws::{HuntCrossley, RegularizedCoulomb};
pub use events::{
    ImpactOptions, ImpactRecord, ImpactRun, ImpactTermination, SiteRef, simulate_with_impacts,
};
pub use geometry::{ContactGeometry, Shape};
pub use geometry_pairs::unsupported;
pub use impulse::{
    ContactRegime, ImpactLaw, ImpactReport, SiteImpulse, UnilateralContact, apply_impact,
};
pub use limits::{JointLimit, JointLimitSpring, LimitEnforcement, install_joint_limits};
