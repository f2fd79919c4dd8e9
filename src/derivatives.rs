//! Exact derivatives of the dynamics: of the inverse dynamics τ with respect
//! to q, u and du/dt, and of the forward dynamics du/dt with respect to q, u
//! and the applied generalized forces. Analytical (a tangent-linear
//! recursive Newton-Euler pass), never finite differences.
//!
//! # Coordinates: the tangent of q
//! Derivatives with respect to q are taken along the model's retraction
//! [`Model::retract`](crate::Model::retract), `q ⊕ δq`, with one tangent
//! coordinate per generalized speed (length [`nu`](crate::Model::nu), the
//! speeds' order):
//!
//! | joint | tangent coordinates `δq` |
//! |---|---|
//! | revolute, prismatic | the angle or displacement itself |
//! | free | `δp` (the translation, parent joint-frame components, as `p += δp`), then the rotation vector `δθ` in the child-side (body) frame: `Q ← Q ⊗ exp(δθ/2)` |
//! | spherical | the body-frame rotation vector `δθ`, as for the free joint |
//! | planar | the motion at the constant speeds `(δv_x, δv_y, δω)` for unit time |
//!
//! So `∂/∂δq_r` is the derivative along the motion the speed `u_r = 1`
//! gives: the child of speed r's joint and its subtree move by the twist
//! `S_r`. Pinocchio's free-flyer tangent (`integrate`: translation in the
//! body frame) differs from this one by the rotation `R` of the translation
//! part (`δp = R δp_Pin`); the cross-check script
//! `scripts/pinocchio/derivatives_reference.py` converts.
//!
//! # What is computed
//! With `τ = ID(q, u, du/dt) = M du/dt + C − F` ([`crate::inverse_dynamics`]),
//! [`Model::inverse_dynamics_derivatives`](crate::Model::inverse_dynamics_derivatives)
//! writes
//!
//! ```text
//! ∂τ/∂δq (nu x nu),   ∂τ/∂u (nu x nu),   ∂τ/∂(du/dt) = M (nu x nu)
//! ```
//!
//! and [`Model::udot_derivatives`](crate::Model::udot_derivatives), from the
//! identity `ID(q, u, du/dt(q, u)) = τ_applied` differentiated at the forward
//! dynamics' `du/dt`,
//!
//! ```text
//! ∂(du/dt)/∂δq = −M⁻¹ ∂τ/∂δq,   ∂(du/dt)/∂u = −M⁻¹ ∂τ/∂u,   ∂(du/dt)/∂τ_applied = M⁻¹
//! ```
//!
//! (Pinocchio's `computeRNEADerivatives` and `computeABADerivatives`; τ_applied
//! is a generalized force added on the speeds, as a force element's
//! `add_generalized_force` does.) Time is held fixed: there is no `∂/∂t`
//! (a prescribed motion gives its position, rate and acceleration at t, not
//! the jerk that `∂/∂t` of its bias would need: with prescribed coordinates
//! `q_p(t)`, `∂τ/∂t = Σ_p (∂τ/∂q_p q̇_p + ∂τ/∂q̇_p q̈_p + ∂τ/∂q̈_p q⃛_p)`,
//! and [`PrescribedMotion`](crate::motion::PrescribedMotion) offers no
//! `q⃛_p`). The linearization needs none: its `A` and `B` are taken at a
//! fixed t.
//!
//! # The tangent pass
//! One direction per column, O(n) each, in world components about the
//! computation origin O' (held fixed: τ does not depend on it). For a
//! direction `δq_r` of joint j, every body k of j's subtree moves rigidly by
//! the twist `S_r`, so its world quantities change as
//!
//! ```text
//! δS_c = S_r ×ᵐ S_c              (columns of joints below j, and j's own columns fixed in its child)
//! δI_k y = S_r ×* (I_k y) − I_k (S_r ×ᵐ y)
//! ```
//!
//! (a free joint's translation columns are fixed in its parent: `δS_c = 0`
//! for its own rotation), and the recursion of [`crate::inverse_dynamics`] is
//! differentiated term by term:
//!
//! ```text
//! δv_k = δv_parent + Σ_c (δS_c u_c + S_c δu_c)            (= δv_parent + δv_rel)
//! δa_k = δa_parent + δv_parent ×ᵐ v_rel + v_parent ×ᵐ δv_rel + δc_J
//!        + Σ_c (δS_c du_c/dt + S_c δ(du_c/dt))
//! δf_k = δI_k (a_k − a_g) + I_k δa_k + δv_k ×* I_k v_k + v_k ×* (δI_k v_k + I_k δv_k)
//! δτ_c = δS_c · f_c + S_c · δf_c − δτ^el_c                 (f, δf summed over the subtree)
//! ```
//!
//! with `a_g = (0, g)` the force elements' uniform field (gravity: the
//! wrench `m_k g` at the moving mass centre is `I_k a_g`), `δc_J` the free
//! joint's across-joint bias `v_t ×ᵐ v_r` differentiated, a prescribed
//! joint's axis turned as any column below j, and `δτ^el` the force
//! elements' generalized stiffness or damping (see
//! [`ForceDerivatives`](crate::ForceDerivatives)). Directions of `u` and
//! `du/dt` move nothing (`δS = δI = 0`). The whole Jacobian costs
//! O(n · nu) and allocates nothing: every buffer is in
//! [`DynamicsDerivatives`], sized once.
//!
//! # Force elements
//! Uniform gravity and the joint spring-dampers are exact. Any other
//! element must implement
//! [`ForceElement::add_derivatives`](crate::ForceElement::add_derivatives);
//! one that does not is refused with
//! [`EvalError::DerivativesUnavailable`]
//! naming it.
//!
//! # Prescribed joints
//! Their motion at t enters exactly: their axes move with the subtree they
//! sit in, and their rates and accelerations `S q̇(t)`, `S q̈(t)` are
//! differentiated with the axis. They have no speed, hence no row or column.

use nalgebra::{DMatrix, Vector3};

use crate::Model;
use crate::model::EvalError;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::buffer;

/// The exact derivatives of the dynamics at one state, and every buffer
/// their evaluation needs (sized once by [`DynamicsDerivatives::new`]:
/// seven nu x nu matrices and O(n) per-body storage). Filled by
/// [`Model::inverse_dynamics_derivatives`] and [`Model::udot_derivatives`];
/// the module docs of [`crate::derivatives`] give the equations and the
/// tangent coordinates of q.
#[derive(Debug, Clone)]
pub struct DynamicsDerivatives {
    pub(crate) model_id: u64,
    pub(crate) tau: Vec<f64>,
    pub(crate) udot: Vec<f64>,
    pub(crate) dtau_dq: DMatrix<f64>,
    pub(crate) dtau_du: DMatrix<f64>,
    pub(crate) mass_matrix: DMatrix<f64>,
    pub(crate) dudot_dq: DMatrix<f64>,
    pub(crate) dudot_du: DMatrix<f64>,
    pub(crate) inverse_mass_matrix: DMatrix<f64>,
    pub(crate) factor: DMatrix<f64>,
    pub(crate) stiffness: DMatrix<f64>,
    pub(crate) damping: DMatrix<f64>,
    pub(crate) uniform_field: Vector3<f64>,
    pub(crate) pass: TangentBuffers,
}

/// Per-body storage of the tangent pass.
#[derive(Debug, Clone)]
pub(crate) struct TangentBuffers {
    pub inertia: Vec<Inertia>,
    pub acceleration: Vec<Motion>,
    /// Body wrenches summed over each subtree (after the base pass).
    pub subtree_wrench: Vec<Force>,
    pub dv: Vec<Motion>,
    pub da: Vec<Motion>,
    pub df: Vec<Force>,
    pub in_subtree: Vec<bool>,
}

impl DynamicsDerivatives {
    /// Buffers for `model` (usable with it and its clones only). An
    /// allocator that refuses them fails as any allocation does
    /// (`handle_alloc_error`); [`DynamicsDerivatives::try_new`] reports
    /// [`EvalError::WorkspaceTooLarge`] instead.
    pub fn new(model: &Model) -> DynamicsDerivatives {
        DynamicsDerivatives::try_new(model).unwrap_or_else(|e| {
            let bytes = match e {
                EvalError::WorkspaceTooLarge { bytes, .. } => {
                    usize::try_from(bytes).unwrap_or(usize::MAX)
                }
                _ => 0,
            };
            let layout = std::alloc::Layout::from_size_align(bytes.min(isize::MAX as usize - 7), 8)
                .unwrap_or(std::alloc::Layout::new::<u64>());
            std::alloc::handle_alloc_error(layout)
        })
    }

    /// As [`DynamicsDerivatives::new`], or [`EvalError::WorkspaceTooLarge`]
    /// if a buffer cannot be allocated.
    pub fn try_new(model: &Model) -> Result<DynamicsDerivatives, EvalError> {
        let (nb, nu) = (model.bodies.len(), model.nu);
        let dense = |what: &'static str| -> Result<DMatrix<f64>, EvalError> {
            let len = nu.checked_mul(nu).ok_or(EvalError::WorkspaceTooLarge {
                what,
                bytes: nu as u128 * nu as u128 * 8,
                nu,
            })?;
            Ok(DMatrix::from_vec(nu, nu, buffer(what, f64::NAN, len, nu)?))
        };
        Ok(DynamicsDerivatives {
            model_id: model.id,
            tau: buffer("derivatives: tau", f64::NAN, nu, nu)?,
            udot: buffer("derivatives: du/dt", f64::NAN, nu, nu)?,
            dtau_dq: dense("derivatives: dtau/dq")?,
            dtau_du: dense("derivatives: dtau/du")?,
            mass_matrix: dense("derivatives: mass matrix")?,
            dudot_dq: dense("derivatives: d(du/dt)/dq")?,
            dudot_du: dense("derivatives: d(du/dt)/du")?,
            inverse_mass_matrix: dense("derivatives: inverse mass matrix")?,
            factor: dense("derivatives: Cholesky factor")?,
            stiffness: dense("derivatives: force stiffness")?,
            damping: dense("derivatives: force damping")?,
            uniform_field: Vector3::zeros(),
            pass: TangentBuffers {
                inertia: buffer("derivatives: inertias", Inertia::ZERO, nb, nu)?,
                acceleration: buffer("derivatives: accelerations", Motion::ZERO, nb, nu)?,
                subtree_wrench: buffer("derivatives: wrenches", Force::ZERO, nb, nu)?,
                dv: buffer("derivatives: twist tangents", Motion::ZERO, nb, nu)?,
                da: buffer("derivatives: acceleration tangents", Motion::ZERO, nb, nu)?,
                df: buffer("derivatives: wrench tangents", Force::ZERO, nb, nu)?,
                in_subtree: buffer("derivatives: subtree marks", false, nb, nu)?,
            },
        })
    }

    /// [`EvalError::WorkspaceMismatch`] unless the buffers were made for `model`.
    pub(crate) fn check(&self, model: &Model) -> Result<(), EvalError> {
        if self.model_id != model.id {
            return Err(EvalError::WorkspaceMismatch {
                ws_bodies: self.pass.inertia.len(),
                ws_nu: self.tau.len(),
                bodies: model.num_bodies(),
                nu: model.nu(),
            });
        }
        Ok(())
    }

    /// The generalized forces τ at the state of the last call (length nu):
    /// the inverse dynamics at the given du/dt, or, after
    /// [`Model::udot_derivatives`], at the forward dynamics' du/dt (zero to
    /// round-off).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// `∂τ/∂δq` (nu x nu): column c is the derivative along tangent
    /// coordinate c of q (see the module docs for the tangent).
    #[doc(alias = "dtau_dq")]
    pub fn tau_wrt_q(&self) -> &DMatrix<f64> {
        &self.dtau_dq
    }

    /// `∂τ/∂u` (nu x nu).
    #[doc(alias = "dtau_dv")]
    pub fn tau_wrt_u(&self) -> &DMatrix<f64> {
        &self.dtau_du
    }

    /// `∂τ/∂(du/dt) = M`, the mass matrix (nu x nu, symmetric to round-off),
    /// formed by the tangent pass (not by the composite-rigid-body pass).
    #[doc(alias = "dtau_da")]
    pub fn tau_wrt_udot(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }

    /// The forward dynamics' du/dt (length nu) after
    /// [`Model::udot_derivatives`]; NaN after
    /// [`Model::inverse_dynamics_derivatives`] alone.
    pub fn udot(&self) -> &[f64] {
        &self.udot
    }

    /// `∂(du/dt)/∂δq = −M⁻¹ ∂τ/∂δq` (nu x nu) after
    /// [`Model::udot_derivatives`]; NaN after
    /// [`Model::inverse_dynamics_derivatives`] alone.
    #[doc(alias = "ddq_dq")]
    pub fn udot_wrt_q(&self) -> &DMatrix<f64> {
        &self.dudot_dq
    }

    /// `∂(du/dt)/∂u = −M⁻¹ ∂τ/∂u` (nu x nu) after
    /// [`Model::udot_derivatives`]; NaN otherwise.
    #[doc(alias = "ddq_dv")]
    pub fn udot_wrt_u(&self) -> &DMatrix<f64> {
        &self.dudot_du
    }

    /// `∂(du/dt)/∂τ_applied = M⁻¹` (nu x nu) after
    /// [`Model::udot_derivatives`]; NaN otherwise.
    #[doc(alias = "Minv")]
    pub fn udot_wrt_tau(&self) -> &DMatrix<f64> {
        &self.inverse_mass_matrix
    }
}

/// How a Jacobian of the dynamics is formed where both ways are offered
/// ([`MultibodySystem::with_jacobian`](crate::MultibodySystem::with_jacobian),
/// [`Linearizer::jacobian`](crate::linearize::Linearizer::jacobian)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum JacobianMethod {
    /// Finite differences of the equations of motion (each user's own
    /// scheme: Salane's adaptive forward differences for the ODE layer,
    /// Richardson-extrapolated central differences for the linearization).
    /// The default: it works with every force element.
    #[default]
    FiniteDifference,
    /// The exact derivatives of [`Model::udot_derivatives`]: every force
    /// element must offer its derivatives
    /// ([`ForceElement::add_derivatives`](crate::ForceElement::add_derivatives)),
    /// else the evaluation fails with
    /// [`EvalError::DerivativesUnavailable`] naming it.
    Exact,
}
