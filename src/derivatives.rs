//! Exact derivatives of the dynamics: of the inverse dynamics τ with respect
//! to q, u and du/dt, and of the forward dynamics du/dt with respect to q, u
//! and the applied generalized forces. Analytical (the derivatives of the
//! recursive Newton-Euler pass, all columns in one sweep), never finite
//! differences.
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
//! `add_generalized_force` does.) Both also write the explicit time
//! derivatives (see [Time](#time-the-prescribed-motion)):
//!
//! ```text
//! ∂τ/∂t (nu, at fixed q, u, du/dt),   ∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t (nu, at fixed q, u, τ_applied)
//! ```
//!
//! # Time: the prescribed motion
//! At fixed q, u (and du/dt) the dynamics depend on t through the
//! prescribed coordinates `q_p(t)` and the force elements' own time
//! dependence:
//!
//! ```text
//! ∂τ/∂t = Σ_p (∂τ/∂q_p q̇_p + ∂τ/∂q̇_p q̈_p + ∂τ/∂q̈_p q⃛_p) − ∂F/∂t
//! ```
//!
//! formed by one more tangent pass (O(n)) in which every prescribed joint
//! moves along its rate, its rate along its acceleration and its
//! acceleration along its jerk `q⃛_p`
//! ([`PrescribedMotion::jerk`](crate::motion::PrescribedMotion::jerk)).
//! Body k then moves rigidly by the prescribed part of its twist,
//! `w_k = Σ_{p ≤ k} A_p q̇_p` (A_p the world axis of prescribed joint p on
//! the path from the root to k), which takes the place of `S_r` below,
//! body by body: `δS_c = w_k ×ᵐ S_c` for every column of k's joint,
//! `δI_k y = w_k ×* (I_k y) − I_k (w_k ×ᵐ y)`, a prescribed axis turns with
//! its parent, `δA_p = w_parent ×ᵐ A_p`, and its terms differentiate as
//!
//! ```text
//! δ(A_p q̇_p) = δA_p q̇_p + A_p q̈_p,   δ(A_p q̈_p) = δA_p q̈_p + A_p q⃛_p
//! ```
//!
//! The speeds and du/dt do not move. `∂F/∂t` is the elements' generalized
//! time rate at fixed q and u
//! ([`ForceElement::add_time_derivative`](crate::ForceElement::add_time_derivative));
//! uniform gravity and the joint spring-dampers are time-invariant
//! (gravity moves with the bodies, which the pass carries). A model without
//! prescribed joints and time-invariant elements gives exactly zero.
//!
//! **When t is unavailable.** A prescribed motion whose `jerk` is `None`
//! (an [`FnMotion`](crate::motion::FnMotion) without
//! [`with_jerk`](crate::motion::FnMotion::with_jerk), a user's motion that
//! does not implement it), or a force element that keeps the default of
//! `add_time_derivative` (its time dependence unknown), does not fail the
//! call: the derivatives with respect to q, u, du/dt and τ_applied are
//! written as always, and the time derivatives are NaN-filled, their
//! accessors [`DynamicsDerivatives::tau_wrt_t`] and
//! [`DynamicsDerivatives::udot_wrt_t`] answering
//! [`EvalError::DerivativesUnavailable`] naming the first such joint (body
//! order), else the first such element's type. Never a silent zero. A
//! non-finite jerk fails the whole call
//! ([`EvalError::NonFiniteInput`] naming the joint), as a non-finite sample
//! does. The linearization needs no `∂/∂t` (its `A` and `B` are taken at a
//! fixed t), nor does the ODE layer's exact state Jacobian
//! ([`MultibodySystem::with_jacobian`](crate::MultibodySystem::with_jacobian):
//! Radau5 uses `∂f/∂y` alone).
//!
//! # The tangent pass (the reference)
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
//! `du/dt` move nothing (`δS = δI = 0`). This pass is the reference: the
//! evaluations use the sweep below, which gives the same numbers to
//! round-off (`tests/derivatives_sweep.rs` compares them on random trees).
//!
//! # The all-columns sweep
//! The tangent recursion has a closed form in the subtree of j (by the
//! Jacobi identity, `S ×ᵐ (x ×ᵐ y) = (S ×ᵐ x) ×ᵐ y + x ×ᵐ (S ×ᵐ y)`, and
//! induction from j down; Carpentier & Mansard, "Analytical derivatives of
//! rigid body dynamics algorithms", RSS 2018, in world components). For
//! column r of joint j, let `w = v_parent + Σ_{c∈P} S_c u_c` be the twist of
//! what stays put (`P`: j's columns fixed in its parent, a free joint's
//! translations, a 1-DOF joint's own column) and
//! `α = a_parent + v_parent ×ᵐ Σ_{c∈P} S_c u_c + Σ_{c∈P} S_c du_c/dt` its
//! acceleration. Then for every body k below j (inclusive)
//!
//! ```text
//! δv_k = S_r ×ᵐ (v_k − w),   δa_k = S_r ×ᵐ (a_k − α) + β_r ×ᵐ (v_k − w),   β_r = w ×ᵐ S_r
//! δf_k = S_r ×* f^I_k + I_k γ_r + İ_k β_r + β_r ×* I_k v_k,   γ_r = S_r ×ᵐ (a_g − α) − β_r ×ᵐ w
//! ```
//!
//! with `f^I_k = I_k (a_k − a_g) + v_k ×* I_k v_k` and `İ_k = v_k ×* I_k − I_k (v_k ×ᵐ)`
//! (the rate of the world inertia, a symmetric 6 x 6). Along `u_r`,
//! `δv_k = S_r`, `δa_k = S_r ×ᵐ v_k + κ_r` with
//! `κ_r = v_parent ×ᵐ S_r (+ S_r ×ᵐ v_rot or v_trans ×ᵐ S_r for a free joint's translation or rotation column) − S_r ×ᵐ v_j`,
//! so `δf_k = I_k κ_r + İ_k S_r + S_r ×* I_k v_k`; along `du_r/dt`,
//! `δf_k = I_k S_r`. Every sum over a subtree is then one of the composite
//! quantities `Ic_k = Σ I`, `İc_k = Σ İ`, `H_k = Σ I v`, `F^I_k = Σ f^I`
//! and the subtree wrench `F_k`, formed in one backward pass. With, per
//! speed c of body k,
//!
//! ```text
//! A_c = Ic_k S_c,   B_c = İc_k S_c − S_c ×* H_k,   D_c = −S_c ×* (F^I_k − F_k)
//! ```
//!
//! (`(x ×ᵐ S_c) · f = −x · (S_c ×* f)` moves every per-column factor out
//! of the body's sums), an entry with row c at or below column r's joint is
//!
//! ```text
//! ∂τ_c/∂δq_r = γ_r · A_c + β_r · B_c + S_r · D_c − K_cr   (− (S_r ×ᵐ S_c) · F_k if c is j's own column in P)
//! ∂τ_c/∂u_r  = κ_r · A_c + S_r · B_c − C_cr
//! M_cr       = S_r · A_c
//! ```
//!
//! and one with row c above j is `S_c · δF_j` with j's subtree wrench
//! tangents `δF_j = S_r ×* F^I_j + Ic_j γ_r + İc_j β_r + β_r ×* H_j`
//! (along q), `Ic_j κ_r + İc_j S_r + S_r ×* H_j` (along u) and
//! `Ic_j S_r` (M, the composite-rigid-body algorithm). `K` and `C` are the
//! force elements' generalized stiffness and damping; speeds on different
//! branches couple through them alone. Body 0 on a free joint seen from
//! the computation frame reads its translation speeds as zero (`w` omits
//! them, and their `u` columns are `−C` alone), as in the kinematics pass.
//! The cost is O(n) per body (the 6 x 6 `İ`) plus a few 6-vector products
//! per pair (speed, ancestor speed): O(n d) for depth d, against the
//! tangent pass's O(n · nu); it allocates nothing: every buffer is in
//! [`DynamicsDerivatives`], sized once.
//!
//! # The derivatives of du/dt
//! `M = Uᵀ U` by a dense Cholesky factorization, `M⁻¹ = Yᵀ Y` with
//! `Y = U⁻ᵀ` (about nu³/3 multiply-adds), `∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t`,
//! and `−M⁻¹ ∂τ/∂δq`,
//! `−M⁻¹ ∂τ/∂u` by two matrix products (2 nu³ each, as Pinocchio's
//! `computeABADerivatives` forms them).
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
//! differentiated with the axis. They have no speed, hence no row or column
//! (their drive forces have no derivatives here); they are what `∂/∂t`
//! differentiates along (see [Time](#time-the-prescribed-motion)).

use nalgebra::{DMatrix, Vector3};

use crate::Model;
use crate::math::inertia_rate::InertiaRate;
use crate::math::spd_inverse::panel_len;
use crate::model::EvalError;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::buffer;

/// The exact derivatives of the dynamics at one state, and every buffer
/// their evaluation needs (sized once by [`DynamicsDerivatives::new`]:
/// seven nu x nu matrices, four nu-vectors for the time derivatives and
/// O(n) per-body storage). Filled by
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
    /// `∂τ/∂t` (nu); NaN while `time_unavailable` is set.
    pub(crate) dtau_dt: Vec<f64>,
    /// `∂(du/dt)/∂t` (nu); NaN after the inverse dynamics' derivatives alone.
    pub(crate) dudot_dt: Vec<f64>,
    /// The force elements' generalized time rate `∂F/∂t` (nu).
    pub(crate) force_time_rate: Vec<f64>,
    /// Why the time derivatives of the last call are unavailable, if they are.
    pub(crate) time_unavailable: Option<TimeUnavailable>,
    /// Whether `dudot_dt` belongs to the last call (a successful
    /// `udot_derivatives` with the time column).
    pub(crate) udot_time_formed: bool,
    /// The first force element of the last call whose time dependence is
    /// unknown (its type name).
    pub(crate) element_time_unknown: Option<&'static str>,
    /// The joints' names, to name a prescribed joint without a jerk.
    pub(crate) joint_names: Vec<String>,
    /// `U` of the Cholesky factorization `M = Uᵀ U`.
    pub(crate) factor: DMatrix<f64>,
    /// `U⁻ᵀ` in panels of four columns (`math::spd_inverse`).
    pub(crate) inverse_factor: Vec<f64>,
    pub(crate) stiffness: DMatrix<f64>,
    pub(crate) damping: DMatrix<f64>,
    pub(crate) uniform_field: Vector3<f64>,
    pub(crate) pass: TangentBuffers,
    /// Per-body and per-speed storage of the all-columns sweep.
    pub(crate) sweep: SweepBuffers,
    /// Whether the columns come from the tangent pass (the reference)
    /// rather than the sweep.
    pub(crate) reference: bool,
}

/// Per-body and per-speed storage of the sweep (sized once, in
/// [`DynamicsDerivatives`]).
#[derive(Debug, Clone)]
pub(crate) struct SweepBuffers {
    /// Composite inertia `Ic_k = Σ_sub I` of each subtree.
    pub composite: Vec<Inertia>,
    /// Its rate `İc_k = Σ_sub (v ×* I − I v ×ᵐ)` (nine numbers, see
    /// [`InertiaRate`]).
    pub composite_rate: Vec<InertiaRate>,
    /// Subtree momentum `H_k = Σ_sub I v`.
    pub momentum: Vec<Force>,
    /// Subtree inertial wrench `F^I_k = Σ_sub (I (a − a_g) + v ×* I v)`.
    pub inertial: Vec<Force>,
    /// Per speed c of body k: `A_c = Ic_k S_c`.
    pub a: Vec<Force>,
    /// `B_c = İc_k S_c − S_c ×* H_k`.
    pub b: Vec<Force>,
    /// `D_c = −S_c ×* (F^I_k − F_k)`.
    pub d: Vec<Force>,
    /// Per speed r: `δF^q_r`, the subtree wrench tangent at its body.
    pub gq: Vec<Force>,
    /// `δF^u_r`.
    pub gu: Vec<Force>,
    /// `β_r = w ×ᵐ S_r`.
    pub beta: Vec<Motion>,
    /// `γ_r = S_r ×ᵐ (a_g − α) − β_r ×ᵐ w`.
    pub gamma: Vec<Motion>,
    /// `κ_r` (the u-direction's acceleration offset).
    pub kappa: Vec<Motion>,
    /// `S_r` where `u_r` enters the twists, else zero.
    pub seen: Vec<Motion>,
    /// Per speed, packed for the pair loop (each 6-vector in 8 entries, the
    /// last two zero): `(A_c, B_c, D_c)` as a row.
    pub row: Vec<[f64; 24]>,
    /// `(γ_r, β_r, S_r)` as a column of `∂τ/∂δq`.
    pub col_q: Vec<[f64; 24]>,
    /// `(κ_r, seen S_r)` as a column of `∂τ/∂u`.
    pub col_u: Vec<[f64; 16]>,
    /// Whether speed c's axis is fixed in its joint's parent.
    pub parent_fixed: Vec<bool>,
}

impl SweepBuffers {
    pub(crate) fn try_new(nb: usize, nu: usize) -> Result<SweepBuffers, crate::model::EvalError> {
        Ok(SweepBuffers {
            composite: buffer("derivatives: composite inertias", Inertia::ZERO, nb, nu)?,
            composite_rate: buffer("derivatives: inertia rates", InertiaRate::ZERO, nb, nu)?,
            momentum: buffer("derivatives: subtree momenta", Force::ZERO, nb, nu)?,
            inertial: buffer("derivatives: inertial wrenches", Force::ZERO, nb, nu)?,
            a: buffer("derivatives: sweep A", Force::ZERO, nu, nu)?,
            b: buffer("derivatives: sweep B", Force::ZERO, nu, nu)?,
            d: buffer("derivatives: sweep D", Force::ZERO, nu, nu)?,
            gq: buffer("derivatives: sweep dF/dq", Force::ZERO, nu, nu)?,
            gu: buffer("derivatives: sweep dF/du", Force::ZERO, nu, nu)?,
            beta: buffer("derivatives: sweep beta", Motion::ZERO, nu, nu)?,
            gamma: buffer("derivatives: sweep gamma", Motion::ZERO, nu, nu)?,
            kappa: buffer("derivatives: sweep kappa", Motion::ZERO, nu, nu)?,
            seen: buffer("derivatives: sweep seen axes", Motion::ZERO, nu, nu)?,
            row: buffer("derivatives: sweep rows", [0.0; 24], nu, nu)?,
            col_q: buffer("derivatives: sweep q columns", [0.0; 24], nu, nu)?,
            col_u: buffer("derivatives: sweep u columns", [0.0; 16], nu, nu)?,
            parent_fixed: buffer("derivatives: sweep parent-fixed axes", false, nu, nu)?,
        })
    }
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
    /// Per body: the jerk of its prescribed motion (zero for the others),
    /// read by the time direction.
    pub jerk: Vec<f64>,
}

/// Why the time derivatives are unavailable (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum TimeUnavailable {
    /// The prescribed motion of body `body`'s joint gives no jerk.
    Motion {
        /// The body index.
        body: usize,
    },
    /// A force element (this type) does not state its time dependence.
    Element(&'static str),
    /// The last call did not form the column: it failed, or it was a
    /// derivative call that skips the time column (the exact state
    /// Jacobian and the exact linearization, which hold t fixed).
    NotFormed,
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
            dtau_dt: buffer("derivatives: dtau/dt", f64::NAN, nu, nu)?,
            dudot_dt: buffer("derivatives: d(du/dt)/dt", f64::NAN, nu, nu)?,
            force_time_rate: buffer("derivatives: force time rate", 0.0, nu, nu)?,
            time_unavailable: Some(TimeUnavailable::NotFormed),
            udot_time_formed: false,
            element_time_unknown: None,
            joint_names: model.joints.iter().map(|j| j.joint.name.clone()).collect(),
            factor: dense("derivatives: Cholesky factor")?,
            inverse_factor: {
                let what = "derivatives: inverse Cholesky factor";
                let len = panel_len(nu).ok_or(EvalError::WorkspaceTooLarge {
                    what,
                    bytes: (nu as u128 + 3) * nu as u128 * 8,
                    nu,
                })?;
                buffer(what, f64::NAN, len, nu)?
            },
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
                jerk: buffer("derivatives: jerks", 0.0, nb, nu)?,
            },
            sweep: SweepBuffers::try_new(nb, nu)?,
            reference: false,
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

    /// Test support, not part of the API: `true` makes the next calls form
    /// the columns of `∂τ/∂δq`, `∂τ/∂u` and `M` by one tangent pass per
    /// column (the reference formulation, O(n) each) instead of the
    /// all-columns sweep. The results agree to round-off.
    #[doc(hidden)]
    pub fn use_tangent_reference(&mut self, on: bool) {
        self.reference = on;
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

    /// `∂τ/∂(du/dt) = M`, the mass matrix (nu x nu, symmetric), formed by
    /// the sweep's composite inertias (`M_cr = S_c · Ic S_r`, the
    /// composite-rigid-body algorithm; module docs).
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

    /// `∂τ/∂t` (length nu) at fixed q, u and du/dt: the prescribed motion's
    /// and the force elements' time dependence (see the module docs).
    /// Errors: [`EvalError::DerivativesUnavailable`] naming the prescribed
    /// joint whose motion gives no jerk, or the force element whose time
    /// dependence is unknown (the values are then NaN); the q and u
    /// derivatives of the same call are valid regardless. The calls only
    /// mark the column; the error (its message) is formed here, on request.
    #[doc(alias = "dtau_dt")]
    pub fn tau_wrt_t(&self) -> Result<&[f64], EvalError> {
        self.time_available().map(|()| &self.dtau_dt[..])
    }

    /// `∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t` (length nu) at fixed q, u and applied
    /// generalized forces, after [`Model::udot_derivatives`]. Errors: as
    /// [`DynamicsDerivatives::tau_wrt_t`], and
    /// [`EvalError::DerivativesUnavailable`] after
    /// [`Model::inverse_dynamics_derivatives`] (which does not form it) or
    /// after a failed call (no column of an earlier call is returned).
    #[doc(alias = "ddq_dt")]
    pub fn udot_wrt_t(&self) -> Result<&[f64], EvalError> {
        self.time_available()?;
        if !self.udot_time_formed {
            return Err(EvalError::DerivativesUnavailable {
                element: "d(du/dt)/dt".to_owned(),
                reason: "it is formed by Model::udot_derivatives; the last call was Model::inverse_dynamics_derivatives",
            });
        }
        Ok(&self.dudot_dt[..])
    }

    fn time_available(&self) -> Result<(), EvalError> {
        match self.time_unavailable {
            None => Ok(()),
            Some(TimeUnavailable::Motion { body }) => Err(EvalError::DerivativesUnavailable {
                element: format!("prescribed motion of joint `{}`", self.joint_names[body]),
                reason: "its PrescribedMotion::jerk is None: the time derivatives need the third derivative of q_p(t)",
            }),
            Some(TimeUnavailable::Element(name)) => Err(EvalError::DerivativesUnavailable {
                element: name.to_owned(),
                reason: "the element does not implement ForceElement::add_time_derivative: its time dependence is unknown",
            }),
            Some(TimeUnavailable::NotFormed) => Err(EvalError::DerivativesUnavailable {
                element: "the time column".to_owned(),
                reason: "the last derivative call did not form it (it failed, or it was the exact state Jacobian or linearization, which hold t fixed)",
            }),
        }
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
