//! The reusable workspace: every buffer one evaluation needs, allocated once.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::ForwardDynamics;
use crate::Model;
use crate::algorithms::aba::ArticulatedBuffers;
use crate::error::Error;
use crate::motion::MotionSample;
use crate::spatial::{Force, Inertia, Motion};

/// Buffers for one evaluation of a [`Model`], sized once by
/// [`Workspace::new`] so that evaluating the equations of motion allocates
/// nothing.
///
/// A workspace belongs to the model it was created from (or a clone of it);
/// using it with any other model returns [`Error::WorkspaceMismatch`]. It is
/// cheap to create one per thread.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// The id of the model the buffers were sized (and structurally zeroed) for.
    pub(crate) model_id: u64,
    pub(crate) kin: KinematicsBuffers,
    pub(crate) dynamics: DynamicsBuffers,
    /// The articulated-body pass's buffers (O(n)).
    pub(crate) articulated: ArticulatedBuffers,
}

/// Results of the kinematics pass: poses, velocities, partial velocity tables.
#[derive(Debug, Clone)]
pub(crate) struct KinematicsBuffers {
    pub t: f64,
    /// The coordinates as used (quaternions normalized).
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    /// The computation origin O': absolute position of body 0's frame origin.
    pub origin: Vector3<f64>,
    /// Orientation of each body frame in E (maps body components to E).
    pub rotation: Vec<Matrix3<f64>>,
    /// Body frame origins relative to O', E components.
    pub position: Vec<Vector3<f64>>,
    /// Mass centres relative to O', E components.
    pub com: Vec<Vector3<f64>>,
    /// Inertia tensors about the mass centres in E components.
    pub inertia_world: Vec<Matrix3<f64>>,
    /// Twist of each body.
    pub twist: Vec<Motion>,
    /// The part of each twist that does not multiply a generalized speed
    /// (from prescribed motion): the remainder terms `ω_t`, `v_t`.
    pub twist_remainder: Vec<Motion>,
    /// Spatial acceleration of each body with du/dt = 0.
    pub bias_acceleration: Vec<Motion>,
    /// Partial twist of every generalized speed (motion subspace columns):
    /// the same for every body the speed moves.
    pub partial_twist: Vec<Motion>,
    /// Unit motion vector of each 1-DOF joint (free or prescribed); zero for
    /// other joints.
    pub joint_axis: Vec<Motion>,
    /// Value, rate and second derivative of each 1-DOF joint coordinate
    /// (the second derivative is known only when prescribed; zero otherwise).
    pub joint_sample: Vec<MotionSample>,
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
    /// The mass matrix (nu x nu). Empty (0 x 0) until first needed when the
    /// model's du/dt runs the articulated-body path: see [`Workspace::new`].
    pub mass_matrix: DMatrix<f64>,
    /// Cholesky factor U (upper triangle, M = Uᵀ U) of the mass matrix, or
    /// its tree-sparse `LᵀDL` factor; the hot path fills only the upper
    /// triangle of `mass_matrix`. Allocated with `mass_matrix`.
    pub factor: DMatrix<f64>,
    pub udot: Vec<f64>,
    /// Spatial acceleration of each body at the solved du/dt.
    pub acceleration: Vec<Motion>,
}

impl Workspace {
    /// A workspace sized for `model`: O(n) buffers for the kinematics, the
    /// forces and the articulated-body path, and, when the model's du/dt
    /// uses the mass matrix ([`Model::forward_dynamics`]), the two nu x nu
    /// buffers of the mass matrix and its factor. For a model on the
    /// articulated-body path these are allocated by the first call that
    /// needs them ([`Model::mass_matrix`], [`Model::dynamics`]), so that a
    /// chain of 100,000 links needs no 80 GB matrix to run.
    pub fn new(model: &Model) -> Workspace {
        let (nb, nq, nu) = (model.num_bodies(), model.nq(), model.nu());
        let mut ws = Workspace {
            model_id: model.id,
            kin: KinematicsBuffers {
                t: 0.0,
                q: vec![0.0; nq],
                u: vec![0.0; nu],
                origin: Vector3::zeros(),
                rotation: vec![Matrix3::identity(); nb],
                position: vec![Vector3::zeros(); nb],
                com: vec![Vector3::zeros(); nb],
                inertia_world: vec![Matrix3::zeros(); nb],
                twist: vec![Motion::ZERO; nb],
                twist_remainder: vec![Motion::ZERO; nb],
                bias_acceleration: vec![Motion::ZERO; nb],
                partial_twist: vec![Motion::ZERO; nu],
                joint_axis: vec![Motion::ZERO; nb],
                joint_sample: vec![MotionSample::default(); nb],
            },
            dynamics: DynamicsBuffers {
                external: vec![Force::ZERO; nb],
                joint_forces: vec![0.0; nu],
                prescribed_joint_forces: vec![0.0; nb],
                inertial_bias: vec![Force::ZERO; nb],
                composite: vec![Inertia::ZERO; nb],
                active: vec![0.0; nu],
                bias: vec![0.0; nu],
                mass_matrix: DMatrix::zeros(0, 0),
                factor: DMatrix::zeros(0, 0),
                udot: vec![0.0; nu],
                acceleration: vec![Motion::ZERO; nb],
            },
            // Left empty if the allocator refuses; du/dt then reports it.
            articulated: ArticulatedBuffers::try_new(nb, nu).unwrap_or_default(),
        };
        if model.forward_dynamics() == ForwardDynamics::MassMatrix {
            // The hot path must not allocate: size the dense buffers now
            // (if this fails, du/dt retries and reports the failure).
            let _ = ws.ensure_mass_matrix(nu);
        }
        ws
    }

    /// Allocates the dense mass matrix and factor buffers (nu x nu) if they
    /// are not yet: done by [`Workspace::new`] for models whose du/dt uses the
    /// mass matrix, and on the first request of the mass matrix otherwise.
    #[inline]
    pub(crate) fn ensure_mass_matrix(&mut self, nu: usize) -> Result<(), Error> {
        if self.dynamics.mass_matrix.nrows() == nu && self.dynamics.factor.nrows() == nu {
            return Ok(());
        }
        self.allocate_mass_matrix(nu)
    }

    #[cold]
    fn allocate_mass_matrix(&mut self, nu: usize) -> Result<(), Error> {
        let d = &mut self.dynamics;
        let too_large = Error::WorkspaceTooLarge {
            what: "mass matrix",
            elements: nu.saturating_mul(nu),
        };
        let n2 = nu.checked_mul(nu).ok_or(too_large.clone())?;
        let zeros = || {
            let mut v: Vec<f64> = Vec::new();
            v.try_reserve_exact(n2).ok()?;
            v.resize(n2, 0.0);
            Some(DMatrix::from_vec(nu, nu, v))
        };
        let (m, f) = (zeros().ok_or(too_large.clone())?, zeros().ok_or(too_large)?);
        d.mass_matrix = m;
        d.factor = f;
        Ok(())
    }

    /// Checks that this workspace was sized for `model`.
    pub(crate) fn check(&self, model: &Model) -> Result<(), Error> {
        let ws_bodies = self.kin.rotation.len();
        let ws_nu = self.kin.u.len();
        // The id, not only the sizes: the mass matrix's structural zeros
        // depend on the tree, and are never rewritten.
        if self.model_id != model.id {
            return Err(Error::WorkspaceMismatch {
                ws_bodies,
                ws_nu,
                bodies: model.num_bodies(),
                nu: model.nu(),
            });
        }
        Ok(())
    }
}
