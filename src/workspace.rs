//! The reusable workspace: every buffer one evaluation needs, allocated once.
//!
//! The buffers are grouped by the stage that writes them, so that each path
//! sizes only what it uses:
//!
//! - `KinematicsBuffers` (defined with the model's `Kinematics` view, which
//!   reads it): the kinematics pass (O(n) in the bodies);
//! - `DynamicsBuffers`: the per-body and per-speed results of the dynamics
//!   pass (O(n)), and, as a group of its own, the dense nu x nu storage of
//!   the mass-matrix path (`mass_matrix`, `factor`: O(nu²)), sized by
//!   `DynamicsBuffers::try_alloc_dense`;
//! - `ArticulatedBuffers`: the O(n) articulated-body
//!   path, which needs no dense matrix: on models whose du/dt runs it
//!   ([`Model::forward_dynamics`]), the dense group is allocated only when
//!   the mass matrix is requested.

use nalgebra::DMatrix;

use crate::math::articulated_inertia::ArticulatedInertia;
use crate::model::EvalError;
pub(crate) use crate::model::view::{KinematicsBuffers, buffer};
use crate::spatial::{Force, Inertia, Motion};
use crate::{ForwardDynamics, Model};

/// Buffers for one evaluation of a [`Model`], sized once by
/// [`Workspace::new`] or [`Workspace::try_new`] so that evaluating the
/// equations of motion allocates nothing.
///
/// A workspace belongs to the model it was created from (or a clone of it);
/// using it with any other model returns [`EvalError::WorkspaceMismatch`]. It is
/// cheap to create one per thread.
///
/// Its size is O(n) in the bodies plus, for the mass-matrix path, two dense
/// nu x nu matrices: 16 nu² bytes, 160 GB for a chain of 100,000 links. A
/// model whose du/dt runs the articulated-body path (the default above 8
/// speeds, see [`ForwardDynamics`]) gets the dense storage only when
/// [`Model::mass_matrix`] or [`Model::dynamics`] first asks for it. A size
/// the allocator refuses is reported as [`EvalError::WorkspaceTooLarge`]: by
/// [`Workspace::try_new`] up front, or by the evaluation that needs it.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// The id of the model the buffers were sized (and structurally zeroed) for.
    pub(crate) model_id: u64,
    pub(crate) kin: KinematicsBuffers,
    pub(crate) dynamics: DynamicsBuffers,
    /// The articulated-body path's group (O(n)).
    pub(crate) articulated: ArticulatedBuffers,
    /// The inverse dynamics group (O(n)).
    pub(crate) inverse: InverseBuffers,
}

/// The layout a refused per-body buffer asked for, to hand to the
/// allocator's error handler as an infallible allocation would.
fn layout_of(e: &EvalError) -> std::alloc::Layout {
    let bytes = match e {
        EvalError::WorkspaceTooLarge { bytes, .. } => usize::try_from(*bytes).unwrap_or(usize::MAX),
        _ => 0,
    };
    std::alloc::Layout::from_size_align(bytes.min(isize::MAX as usize - 7), 8)
        .unwrap_or(std::alloc::Layout::new::<u64>())
}

/// A zero nu x nu matrix, or [`EvalError::WorkspaceTooLarge`].
fn dense(what: &'static str, nu: usize) -> Result<DMatrix<f64>, EvalError> {
    let too_large = || EvalError::WorkspaceTooLarge {
        what,
        bytes: nu as u128 * nu as u128 * 8,
        nu,
    };
    let len = nu.checked_mul(nu).ok_or_else(too_large)?;
    Ok(DMatrix::from_vec(nu, nu, buffer(what, 0.0, len, nu)?))
}

/// Buffers of the articulated-body pass, O(n) in size.
#[derive(Debug, Clone)]
pub(crate) struct ArticulatedBuffers {
    /// Articulated inertia `I^A` of each body's subtree.
    pub inertia: Vec<ArticulatedInertia>,
    /// Articulated bias force `p^A` of each body's subtree.
    pub bias: Vec<Force>,
    /// Per speed: the size of the terms that cancel in its pivot of `D`
    /// (`S_r · I^A S_r` plus the parts `(S_r · U_c)² / D_c` its child joints
    /// removed from it), the scale of the pivot test.
    pub pivot_scale: Vec<f64>,
    /// Per speed: the column of `W = U L⁻ᵀ` (`D = L Lᵀ`); for a 1-DOF joint `U`.
    pub w: Vec<Force>,
    /// Per speed: `L⁻¹ y`; for a 1-DOF joint `y`.
    pub y: Vec<f64>,
    /// Per speed: its row of `L`; for a 1-DOF joint `[1/D, ..]`.
    pub factor: Vec<[f64; 6]>,
    /// Spatial acceleration of each body at the solved du/dt.
    pub acceleration: Vec<Motion>,
}

impl ArticulatedBuffers {
    /// Buffers for `nb` bodies and `nu` speeds, or
    /// [`EvalError::WorkspaceTooLarge`] if the allocator refuses them.
    pub fn try_new(nb: usize, nu: usize) -> Result<ArticulatedBuffers, EvalError> {
        Ok(ArticulatedBuffers {
            inertia: buffer(
                "articulated inertias",
                ArticulatedInertia::default(),
                nb,
                nu,
            )?,
            bias: buffer("articulated bias forces", Force::ZERO, nb, nu)?,
            pivot_scale: buffer("pivot scales", 0.0, nu, nu)?,
            w: buffer("articulated joint inertias", Force::ZERO, nu, nu)?,
            y: buffer("articulated joint forces", 0.0, nu, nu)?,
            factor: buffer("joint factors", [0.0; 6], nu, nu)?,
            acceleration: buffer("articulated accelerations", Motion::ZERO, nb, nu)?,
        })
    }
}

/// Buffers of the recursive Newton-Euler inverse dynamics, O(n) in size.
#[derive(Debug, Clone)]
pub(crate) struct InverseBuffers {
    /// Per body, `a_k − a0_k`: its spatial acceleration at the given du/dt
    /// less its velocity-product part `frame_bias_acceleration`, with the
    /// ground's `(0, −g)` of a folded uniform gravity (see `rnea`).
    pub acceleration: Vec<Motion>,
    /// Per body: its net wrench `I a + v ×* I v − f_ext`, then (after the
    /// backward sweep) the wrench its joint transmits to its subtree.
    pub wrench: Vec<Force>,
    /// The generalized forces τ, one per speed.
    pub tau: Vec<f64>,
    /// The drive force of each prescribed joint, in body order.
    pub drive: Vec<f64>,
    /// nu zeros: the speeds and du/dt of the generalized gravity (never written).
    pub zeros: Vec<f64>,
}

impl InverseBuffers {
    /// Buffers for `nb` bodies, `nu` speeds and `np` prescribed joints, or
    /// [`EvalError::WorkspaceTooLarge`] if the allocator refuses them.
    pub fn try_new(nb: usize, nu: usize, np: usize) -> Result<InverseBuffers, EvalError> {
        Ok(InverseBuffers {
            acceleration: buffer("inverse dynamics accelerations", Motion::ZERO, nb, nu)?,
            wrench: buffer("inverse dynamics wrenches", Force::ZERO, nb, nu)?,
            tau: buffer("generalized forces", 0.0, nu, nu)?,
            drive: buffer("drive forces", 0.0, np, nu)?,
            zeros: buffer("zero speeds", 0.0, nu, nu)?,
        })
    }
}

/// Results of the dynamics pass.
#[derive(Debug, Clone)]
pub(crate) struct DynamicsBuffers {
    /// External wrench on each body, then (after the backward pass) on its
    /// whole subtree.
    pub external: Vec<Force>,
    /// Generalized forces added directly on speeds (joint torques, springs).
    pub joint_forces: Vec<f64>,
    /// Joint forces on prescribed coordinates, per body.
    pub prescribed_joint_forces: Vec<f64>,
    /// Subtree sums of `I a_bias + v ×* I v`.
    pub inertial_bias: Vec<Force>,
    /// Composite (subtree) spatial inertias.
    pub composite: Vec<Inertia>,
    /// Generalized active forces F_r.
    pub active: Vec<f64>,
    /// Velocity-dependent part of −F*_r: F*_r = −(M du/dt)_r − bias_r.
    pub bias: Vec<f64>,
    /// The mass matrix (dense group: nu x nu once allocated, 0 x 0 before).
    pub mass_matrix: DMatrix<f64>,
    /// Cholesky factor U (upper triangle, M = Uᵀ U) of the mass matrix; the
    /// hot path fills only the upper triangle of `mass_matrix` (dense group).
    pub factor: DMatrix<f64>,
    pub udot: Vec<f64>,
    /// Spatial acceleration of each body at the solved du/dt.
    pub acceleration: Vec<Motion>,
    /// Subtree sums of the inertial wrench `I a + v ×* I v` at the solved
    /// du/dt (for the drive forces; filled only when a joint is prescribed).
    pub drive_wrench: Vec<Force>,
    /// Whether the applied forces may be taken in free fall (set by the
    /// stage that runs them): the tree's own solves, not the constrained
    /// equations.
    pub free_fall: bool,
    /// Acceleration (E components) of the free-falling frame the force
    /// elements took out of the forces on body 0's subtree (zero unless
    /// `free_fall` and body 0 is on a free joint): the solves find du/dt
    /// relative to it and add it back to the root's translation.
    pub frame_acceleration: nalgebra::Vector3<f64>,
}

impl DynamicsBuffers {
    /// The per-body and per-speed group for `nb` bodies and `nu` speeds,
    /// without the dense storage (0 x 0 until
    /// [`try_alloc_dense`](Self::try_alloc_dense)).
    pub(crate) fn try_new(nb: usize, nu: usize) -> Result<DynamicsBuffers, EvalError> {
        Ok(DynamicsBuffers {
            external: buffer("external wrenches", Force::ZERO, nb, nu)?,
            joint_forces: buffer("joint forces", 0.0, nu, nu)?,
            prescribed_joint_forces: buffer("prescribed joint forces", 0.0, nb, nu)?,
            inertial_bias: buffer("inertial bias wrenches", Force::ZERO, nb, nu)?,
            composite: buffer("composite inertias", Inertia::ZERO, nb, nu)?,
            active: buffer("generalized active forces", 0.0, nu, nu)?,
            bias: buffer("bias forces", 0.0, nu, nu)?,
            mass_matrix: DMatrix::zeros(0, 0),
            factor: DMatrix::zeros(0, 0),
            udot: buffer("du/dt", 0.0, nu, nu)?,
            acceleration: buffer("body accelerations", Motion::ZERO, nb, nu)?,
            drive_wrench: buffer("drive wrenches", Force::ZERO, nb, nu)?,
            free_fall: false,
            frame_acceleration: nalgebra::Vector3::zeros(),
        })
    }

    /// Allocates the dense group (mass matrix and its factor, nu x nu, zero:
    /// the structural zeros of M are never written afterwards).
    pub(crate) fn try_alloc_dense(&mut self, nu: usize) -> Result<(), EvalError> {
        self.mass_matrix = dense("dense mass matrix (nu x nu)", nu)?;
        self.factor = dense("Cholesky factor (nu x nu)", nu)?;
        Ok(())
    }
}

impl Workspace {
    /// A workspace sized for `model`; never fails.
    ///
    /// The per-body buffers are about the size of the model itself. When the
    /// model's du/dt uses the mass matrix ([`Model::forward_dynamics`]), the
    /// dense nu x nu storage is allocated now if the allocator grants it
    /// (the hot path must not allocate); on the articulated-body path it is
    /// allocated by the first [`Model::mass_matrix`] or [`Model::dynamics`]
    /// call. An evaluation that needs dense storage the allocator refuses
    /// returns [`EvalError::WorkspaceTooLarge`]. Use [`try_new`](Self::try_new)
    /// to learn that up front.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// let mut b = ModelBuilder::new();
    /// b.add_body(Body::sphere("ball", 1.0, 0.1)?, Parent::Ground, Joint::free("float"))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let mut udot = [0.0; 6];
    /// model.udot(&mut ws, 0.0, &model.neutral_q(), &[0.0; 6], &mut udot)?;
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn new(model: &Model) -> Workspace {
        let (nb, nq, nu) = (model.num_bodies(), model.nq(), model.nu());
        // The O(n) groups are no larger than the model already in memory; an
        // allocator that refuses them fails as any allocation does.
        let kin = KinematicsBuffers::try_new(nb, nq, nu)
            .unwrap_or_else(|e| std::alloc::handle_alloc_error(layout_of(&e)));
        let mut dynamics = DynamicsBuffers::try_new(nb, nu)
            .unwrap_or_else(|e| std::alloc::handle_alloc_error(layout_of(&e)));
        let articulated = ArticulatedBuffers::try_new(nb, nu)
            .unwrap_or_else(|e| std::alloc::handle_alloc_error(layout_of(&e)));
        let inverse = InverseBuffers::try_new(nb, nu, model.num_prescribed())
            .unwrap_or_else(|e| std::alloc::handle_alloc_error(layout_of(&e)));
        // Without the dense group the workspace still serves the O(n) paths;
        // the dense ones retry and report the error.
        if model.forward_dynamics() == ForwardDynamics::MassMatrix
            && dynamics.try_alloc_dense(nu).is_err()
        {
            dynamics.mass_matrix = DMatrix::zeros(0, 0);
            dynamics.factor = DMatrix::zeros(0, 0);
        }
        Workspace {
            model_id: model.id,
            kin,
            dynamics,
            articulated,
            inverse,
        }
    }

    /// A workspace sized for `model`, or [`EvalError::WorkspaceTooLarge`] naming
    /// the buffer and its size if the allocator refuses any of them (the
    /// dense nu x nu storage of the mass-matrix path, on models with tens of
    /// thousands of speeds forced onto that path). On the articulated-body
    /// path the dense storage is not allocated here (see [`Workspace::new`]).
    ///
    /// A refusal is what the allocator reports at once; on a system that
    /// overcommits memory, a grant it cannot back later is beyond what the
    /// process can see.
    pub fn try_new(model: &Model) -> Result<Workspace, EvalError> {
        let (nb, nq, nu) = (model.num_bodies(), model.nq(), model.nu());
        let mut dynamics = DynamicsBuffers::try_new(nb, nu)?;
        if model.forward_dynamics() == ForwardDynamics::MassMatrix {
            dynamics.try_alloc_dense(nu)?;
        }
        Ok(Workspace {
            model_id: model.id,
            kin: KinematicsBuffers::try_new(nb, nq, nu)?,
            dynamics,
            articulated: ArticulatedBuffers::try_new(nb, nu)?,
            inverse: InverseBuffers::try_new(nb, nu, model.num_prescribed())?,
        })
    }

    /// Makes sure the dense group of the mass-matrix path is allocated
    /// (see [`Workspace::new`]): a check on every call, an allocation on the
    /// first call that needs it, [`EvalError::WorkspaceTooLarge`] if refused.
    #[inline]
    pub(crate) fn ensure_dense(&mut self, model: &Model) -> Result<(), EvalError> {
        let nu = model.nu();
        if self.dynamics.mass_matrix.nrows() == nu && self.dynamics.factor.nrows() == nu {
            return Ok(());
        }
        self.allocate_dense(nu)
    }

    #[cold]
    fn allocate_dense(&mut self, nu: usize) -> Result<(), EvalError> {
        let d = &mut self.dynamics;
        d.try_alloc_dense(nu).inspect_err(|_| {
            d.mass_matrix = DMatrix::zeros(0, 0);
            d.factor = DMatrix::zeros(0, 0);
        })
    }

    /// Checks that this workspace was sized for `model`.
    pub(crate) fn check(&self, model: &Model) -> Result<(), EvalError> {
        let ws_bodies = self.kin.rotation.len();
        let ws_nu = self.kin.u.len();
        // The id, not only the sizes: the mass matrix's structural zeros
        // depend on the tree, and are never rewritten.
        if self.model_id != model.id {
            return Err(EvalError::WorkspaceMismatch {
                ws_bodies,
                ws_nu,
                bodies: model.num_bodies(),
                nu: model.nu(),
            });
        }
        Ok(())
    }
}
