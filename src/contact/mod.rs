//! Contact: rigid impacts by the generalized impulse equations and joint
//! limits (this file declares the impact and limit modules; the geometry,
//! broad phase and compliant contact modules sit beside them).
//!
//! | file | what |
//! |---|---|
//! | `impulse.rs` | [`UnilateralContact`], [`ImpactLaw`], [`apply_impact`]: the jump `M Δu = Σ Jᵀ P` with restitution and Coulomb friction |
//! | `impulse_solve.rs` | the impulse problem in contact coordinates: one contact exactly, several by block Gauss-Seidel |
//! | `limits.rs` | [`JointLimit`], [`LimitEnforcement`], the spring-damper [`JointLimitSpring`], [`install_joint_limits`] |
//! | `events.rs` | [`simulate_with_impacts`]: the event-driven run (touchdown as a terminal ODE event, jump, continue), its Zeno rule |

pub mod events;
pub mod impulse;
mod impulse_solve;
pub mod limits;

pub use crate::error::impact::ImpactError;
pub use events::{
    ImpactOptions, ImpactRecord, ImpactRun, ImpactTermination, SiteRef, simulate_with_impacts,
};
pub use impulse::{
    ContactRegime, ImpactLaw, ImpactReport, SiteImpulse, UnilateralContact, apply_impact,
};
pub use limits::{JointLimit, JointLimitSpring, LimitEnforcement, install_joint_limits};
