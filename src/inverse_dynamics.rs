//! Inverse dynamics: the generalized forces τ that the joint actuators must
//! supply so that a given du/dt results, in O(n) by the recursive
//! Newton-Euler algorithm, and the generalized gravity vector.
//!
//! # What is computed
//! For the state `(t, q, u)` and a given `du/dt` (any vector, not only the
//! forward dynamics' solution), [`Model::inverse_dynamics`](crate::Model::inverse_dynamics) returns
//!
//! ```text
//! τ = M(q, t) du/dt + C(q, u, t) − F(q, u, t)
//! ```
//!
//! with `M` the mass matrix, `C` the velocity-product (and prescribed
//! motion) terms and `F` the generalized active forces of the model's force
//! elements (gravity, springs, loads, joint forces), exactly as the forward
//! dynamics treats them; in Kane's notation `τ = −(F_r + F*_r)`. This is the
//! inverse of [`Model::udot`](crate::Model::udot): a model with the extra generalized forces τ
//! applied on its speeds (a [`ForceElement`](crate::ForceElement) calling
//! `add_generalized_force(r, τ_r)`) has exactly this du/dt. Sign: τ_r acts
//! on the joint's child in the direction of its speed u_r (a positive
//! revolute τ turns the child about the joint axis by the right-hand rule,
//! and its reaction acts on the parent).
//!
//! The recursion, every vector in world components about the computation
//! origin O' (see [`Kinematics::computation_origin`](crate::Kinematics::computation_origin)),
//! bodies in index order (parents before children):
//!
//! ```text
//! forward:   a_k = a_parent + c_k + Σ_{r of joint k} S_r du_r/dt
//!            f_k = I_k a_k + v_k ×* I_k v_k − f_k^ext
//! backward:  f_parent += f_k                       (children before parents)
//!            τ_r       = S_r · f_k − τ^el_r         (each free speed r of joint k)
//!            τ_k^drive = S_k · f_k − τ^el_k         (each prescribed joint k)
//! ```
//!
//! where `S_r` is speed r's partial twist (the joint's motion subspace),
//! `c_k = a0_k − a0_parent` the joint's velocity-product acceleration (for a
//! prescribed joint it includes `S_k q̈_k(t)` of its prescribed motion),
//! `I_k` the body's spatial inertia, `v_k` its twist, `f_k^ext` the wrench
//! of the force elements on it and `τ^el` the joint forces the force
//! elements add on a coordinate. After the backward sweep `f_k` is the
//! wrench body k's joint transmits to its subtree.
//!
//! Prescribed joints have no speed: their motion comes from their
//! prescribed functions at `t`, and [`InverseDynamics::drive_forces`]
//! reports the force each drive exerts, the same quantity as
//! [`Dynamics::drive_forces`](crate::Dynamics::drive_forces) (which
//! evaluates it at the forward dynamics' du/dt).
//!
//! # Uniform gravity
//! The model's [`UniformGravity`](crate::UniformGravity) elements (their
//! accelerations summed into one `g`) are not evaluated as forces on every
//! body: as in Pinocchio's `rnea`, the recursion lets the ground accelerate
//! at `−g` (every root body starts from `a_parent = (0, −g)`), which adds
//! the inertial wrench `I_k (0, −g) = −(c_k × m_k g, m_k g)`, exactly the
//! negated gravity wrench, at no cost per body. The results equal those of
//! the per-body forces to round-off (1.7e-15 relative measured, tests/
//! inverse_dynamics_folded_gravity.rs). Other fields (central gravity, a
//! user's own element) stay forces on the bodies. A non-finite `g` is
//! refused with [`EvalError::NonFiniteInput`](crate::EvalError::NonFiniteInput).
//! The forward dynamics ([`Model::udot`](crate::Model::udot)) is unaffected.
//!
//! # The generalized gravity
//! [`Model::generalized_gravity`](crate::Model::generalized_gravity) is τ at rest under gravity alone:
//! `u = 0`, `du/dt = 0`, every prescribed rate and acceleration zero (the
//! prescribed joints at their positions at `t`), and only the force
//! elements that are gravity fields
//! ([`ForceElement::is_gravity`](crate::ForceElement::is_gravity):
//! [`UniformGravity`](crate::UniformGravity) and
//! [`CentralGravity`](crate::gravity::CentralGravity), with its
//! gravity-gradient and J2 terms if enabled). So `g(q) = −F_gravity(q)`,
//! the actuator forces that hold the configuration against gravity, and
//! the drive forces are the prescribed joints' holding forces. Springs,
//! dampers, loads and joint forces are not included. With
//! `UniformGravity` alone it is Pinocchio's `computeGeneralizedGravity`.
//!
//! # Floating bases
//! A free joint's speeds are kane's: the linear velocity of the body origin
//! in world components, then the angular velocity in body components; τ
//! for it is the world-component force and the body-component torque about
//! the body origin that would have to act on the base. (Pinocchio's
//! free-flyer force is in base components: `f_Pin = Rᵀ f_kane`, and its
//! acceleration is `dv/dt` of the body-frame velocity, which the caller
//! converts: see `scripts/pinocchio/README.md`.)
//!
//! # Cost
//! O(n) for n bodies, whatever the number of prescribed joints; no mass
//! matrix is formed, and nothing is allocated per call.
//!
//! ```
//! use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity, Workspace};
//! use nalgebra::Vector3;
//! // A pendulum: a point-like bob of 2 kg at 0.5 m from a hinge about y.
//! let mut b = ModelBuilder::new();
//! b.add_body(
//!     Body::sphere("bob", 2.0, 1e-3)?.with_center_of_mass(Vector3::new(0.0, 0.0, -0.5))?,
//!     Parent::Ground,
//!     Joint::revolute("hinge", Vector3::y()),
//! )?;
//! b.add_force(UniformGravity { acceleration: Vector3::new(0.0, 0.0, -9.81) });
//! let model = b.build()?;
//! let mut ws = Workspace::new(&model);
//! let theta: f64 = 0.3;
//! // Holding torque: τ = m g l sin θ.
//! let g = model.generalized_gravity(&mut ws, 0.0, &[theta])?.generalized_forces()[0];
//! assert!((g - 2.0 * 9.81 * 0.5 * theta.sin()).abs() < 1e-3);
//! // Inverse dynamics, then forward dynamics with nothing applied: the free
//! // pendulum's du/dt needs τ = 0.
//! let mut udot = [0.0];
//! model.udot(&mut ws, 0.0, &[theta], &[1.5], &mut udot)?;
//! let tau = model.inverse_dynamics(&mut ws, 0.0, &[theta], &[1.5], &udot)?.generalized_forces()[0];
//! assert!(tau.abs() < 1e-12);
//! # Ok::<(), kane::Error>(())
//! ```

use crate::kinematics::Kinematics;
use crate::workspace::InverseBuffers;

/// A read-only view of one inverse dynamics evaluation, returned by
/// [`Model::inverse_dynamics`](crate::Model::inverse_dynamics) and
/// [`Model::generalized_gravity`](crate::Model::generalized_gravity).
#[derive(Debug, Clone, Copy)]
pub struct InverseDynamics<'a> {
    pub(crate) kin: Kinematics<'a>,
    pub(crate) buf: &'a InverseBuffers,
}

impl<'a> InverseDynamics<'a> {
    /// The kinematics of the state the forces were evaluated at (for the
    /// generalized gravity: the configuration at rest).
    pub fn kinematics(&self) -> Kinematics<'a> {
        self.kin
    }

    /// The generalized forces τ, one per speed (length
    /// [`Model::nu`](crate::Model::nu)): N for translational speeds, N m for
    /// rotational ones. See the [module docs](self) for the equations and
    /// the sign convention.
    #[doc(alias = "tau")]
    pub fn generalized_forces(&self) -> &'a [f64] {
        &self.buf.tau
    }

    /// The force each prescribed joint's drive exerts (N m revolute, N
    /// prismatic), net of the joint force elements on its coordinate; one
    /// entry per prescribed joint in body order (length
    /// [`Model::num_prescribed`](crate::Model::num_prescribed)), the joints
    /// of [`Dynamics::drive_forces`](crate::Dynamics::drive_forces).
    pub fn drive_forces(&self) -> &'a [f64] {
        &self.buf.drive
    }
}
