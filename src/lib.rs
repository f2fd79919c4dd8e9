#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod attitude;
pub mod constraints;
pub mod diagnostics;
pub mod equations;
pub mod error;
pub mod kinematics;
pub mod linearize;
pub mod model;
pub mod models;
pub mod motion;
pub mod ode;
mod spatial;
pub mod system;
pub mod workspace;

pub use equations::Dynamics;
pub use error::{Error, InertiaDefect};
pub use kinematics::Kinematics;
pub use model::force::{BodyLoad, ForceAccumulator, JointForce, SpringDamper, UniformGravity};
pub use model::{Body, BodyId, Drive, ForceElement, Joint, JointKind, Model, ModelBuilder, Parent};
pub use system::MultibodySystem;
pub use workspace::Workspace;
