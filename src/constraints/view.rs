//! The read-only view of one evaluation of the constrained equations.

use nalgebra::{DMatrix, DMatrixView};

use super::elimination::coeff;
use super::reactions::Reaction;
use super::workspace::Buffers;
use super::{ConstraintError, ConstraintSet};
use crate::equations::DriveForce;
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::check_len;
use crate::workspace::DynamicsBuffers;

/// A read-only view of one evaluation of the constrained equations,
/// returned by [`ConstraintSet::evaluate`].
#[derive(Debug, Clone, Copy)]
pub struct ConstrainedDynamics<'a> {
    pub(crate) set: &'a ConstraintSet,
    pub(crate) kin: Kinematics<'a>,
    /// The tree's equations stage: `M`, `F`, `C` (no tree solve).
    pub(crate) tree: &'a DynamicsBuffers,
    pub(crate) buf: &'a Buffers,
}

impl<'a> ConstrainedDynamics<'a> {
    /// The kinematics of the state.
    pub fn kinematics(&self) -> Kinematics<'a> {
        self.kin
    }

    /// The tree's mass matrix `M` at the state (nu x nu, symmetric, positive
    /// semi-definite: it may be singular where the constrained mass matrix
    /// `Nᵀ M N` is not).
    pub fn mass_matrix(&self) -> &'a DMatrix<f64> {
        &self.tree.mass_matrix
    }

    /// The tree's generalized active forces `F_r` from the model's force
    /// elements (without the inputs of
    /// [`ConstraintWorkspace::generalized_forces_mut`](super::ConstraintWorkspace::generalized_forces_mut)
    /// and without the constraint forces `Aᵀ λ`).
    #[doc(alias = "fr")]
    pub fn generalized_active_forces(&self) -> &'a [f64] {
        &self.tree.active
    }

    /// The tree's generalized inertia forces `F*_r = −(M du/dt)_r − C_r` for
    /// a given `udot` (any vector of length nu, for example
    /// [`udot`](Self::udot)), written into `out`.
    #[doc(alias = "fr_star")]
    pub fn generalized_inertia_forces(
        &self,
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let nu = self.buf.n;
        check_len("du/dt", nu, udot.len())?;
        check_len("out", nu, out.len())?;
        let m = &self.tree.mass_matrix;
        for r in 0..nu {
            let mut s = self.tree.bias[r];
            for c in 0..nu {
                s += m[(r, c)] * udot[c];
            }
            out[r] = -s;
        }
        Ok(())
    }

    /// The constrained generalized accelerations du/dt (all `nu` speeds).
    pub fn udot(&self) -> &'a [f64] {
        &self.buf.udot
    }

    /// The dependent speeds chosen (one per row, in pivot order).
    pub fn dependent_speeds(&self) -> &'a [usize] {
        &self.buf.dep
    }

    /// The independent speeds, in increasing order.
    pub fn independent_speeds(&self) -> &'a [usize] {
        &self.buf.indep
    }

    /// Kane's `A_sr`: the coefficient of the `j`-th independent speed in the
    /// `k`-th dependent speed (`u_d = A_dr u_i + e`). `None` out of range.
    #[doc(alias = "A_sr")]
    pub fn dependent_coefficient(&self, k: usize, j: usize) -> Option<f64> {
        (k < self.buf.m && j < self.buf.indep.len()).then(|| coeff(self.buf, k, j))
    }

    /// The constrained mass matrix `Nᵀ M N` (p x p, symmetric positive
    /// definite), in the order of [`independent_speeds`](Self::independent_speeds).
    pub fn constrained_mass_matrix(&self) -> DMatrixView<'a, f64> {
        let p = self.buf.indep.len();
        DMatrixView::from_slice(&self.buf.mr, p, p)
    }

    /// Row `i` of the constraint Jacobian `A` (length nu).
    pub fn jacobian_row(&self, i: usize) -> Option<&'a [f64]> {
        let n = self.buf.n;
        (i < self.buf.m).then(|| &self.buf.a[i * n..(i + 1) * n])
    }

    /// The velocity term `b` of `A u + b = 0` (m entries).
    pub fn velocity_term(&self) -> &'a [f64] {
        &self.buf.b
    }

    /// The acceleration bias `c` of `A du/dt + c = 0` (m entries).
    pub fn acceleration_bias(&self) -> &'a [f64] {
        &self.buf.c
    }

    /// Largest `|A u + b|` over the rows: the velocity-constraint residual
    /// of the state.
    pub fn velocity_residual(&self) -> f64 {
        let (n, u) = (self.buf.n, self.kinematics().u());
        (0..self.buf.m).fold(0.0f64, |s, i| {
            let row = &self.buf.a[i * n..(i + 1) * n];
            let v = row.iter().zip(u).map(|(a, x)| a * x).sum::<f64>() + self.buf.b[i];
            s.max(v.abs())
        })
    }

    /// Largest `|A du/dt + c|`: how well the solve met the acceleration
    /// constraints (round-off).
    pub fn acceleration_residual(&self) -> f64 {
        let n = self.buf.n;
        (0..self.buf.m).fold(0.0f64, |s, i| {
            let row = &self.buf.a[i * n..(i + 1) * n];
            let v = row
                .iter()
                .zip(&self.buf.udot)
                .map(|(a, x)| a * x)
                .sum::<f64>()
                + self.buf.c[i];
            s.max(v.abs())
        })
    }

    /// The multipliers `λ` of all rows (`M du/dt = F − C + Aᵀ λ`).
    pub fn multipliers(&self) -> &'a [f64] {
        &self.buf.lambda
    }

    /// The multipliers of constraint `k`'s rows.
    pub fn multipliers_of(&self, k: usize) -> Option<&'a [f64]> {
        self.set.row_range(k).map(|r| &self.buf.lambda[r])
    }

    /// The force and torque constraint `k` exerts on its first body (see
    /// [`Reaction`]); `Ok(None)` for a user constraint that does not define
    /// one. Errors: `k` out of range
    /// ([`ConstraintError::InvalidDefinition`]).
    pub fn reaction(&self, k: usize) -> Result<Option<Reaction>, Error> {
        let lambda = self
            .multipliers_of(k)
            .ok_or_else(|| ConstraintError::InvalidDefinition {
                constraint: format!("#{k}"),
                reason: format!("the set has {} constraints", self.set.constraints.len()),
            })?;
        self.set.constraints[k].reaction(&self.kinematics(), lambda)
    }

    /// Generalized force each prescribed joint's drive exerts (N m or N) at
    /// the constrained motion, the constraint forces included: one entry
    /// per prescribed joint, in body order
    /// ([`Model::num_prescribed`](crate::Model::num_prescribed) of them),
    ///
    /// ```text
    /// τ_j = S_j · Σ_subtree(j) (I a + v ×* I v − F_ext) − τ_elements − Σ_i λ_i a_ij
    /// ```
    ///
    /// where the first two terms are the tree's inverse dynamics of the
    /// coordinate at the constrained du/dt (as
    /// [`Dynamics::drive_forces`](crate::Dynamics::drive_forces) for a
    /// tree) and `a_ij` is row `i`'s coefficient of the prescribed rate
    /// `dq_j/dt` ([`ConstraintRows::prescribed_row_mut`](super::ConstraintRows::prescribed_row_mut)):
    /// `Σ_i λ_i a_ij` is the generalized force the constraints exert on the
    /// coordinate, which the drive must balance. So `Σ_j τ_j dq_j/dt` is
    /// the power the drives deliver (virtual work: with conservative force
    /// elements only, `d(T + V)/dt`; the ideal constraints do no work).
    /// A crank prescribed inside a slider-crank is held by its motor against
    /// the loop: this is that motor torque. Allocates the result (see
    /// [`drive_forces_into`](Self::drive_forces_into)).
    ///
    /// Errors: [`ConstraintError::InvalidDefinition`] naming a user
    /// constraint whose rows were written by hand
    /// ([`ConstraintRows::a_row_mut`](super::ConstraintRows::a_row_mut),
    /// [`ConstraintRows::b_mut`](super::ConstraintRows::b_mut)) without
    /// their prescribed-rate coefficients, in a model with prescribed
    /// joints: its share of the drive forces is unknown.
    pub fn drive_forces(&self) -> Result<Vec<DriveForce>, Error> {
        let model = self.kin.model;
        let mut out: Vec<DriveForce> = model
            .topology
            .prescribed
            .iter()
            .map(|&k| DriveForce {
                body: model.body_id_of(k),
                joint: model.joints[k].joint.name.clone(),
                force: 0.0,
            })
            .collect();
        self.drive_forces_into(&mut out)?;
        Ok(out)
    }

    /// The drive forces of [`drive_forces`](Self::drive_forces) written into
    /// `out` (length [`Model::num_prescribed`](crate::Model::num_prescribed)),
    /// one entry per prescribed joint in body order; allocation-free once
    /// `out` holds the joint names. Errors: those of
    /// [`drive_forces`](Self::drive_forces), and a wrong length of `out`.
    pub fn drive_forces_into(&self, out: &mut [DriveForce]) -> Result<(), Error> {
        let model = self.kin.model;
        let prescribed = &model.topology.prescribed;
        check_len("out", prescribed.len(), out.len())?;
        self.check_prescribed_rows()?;
        for (j, (slot, &k)) in out.iter_mut().zip(prescribed).enumerate() {
            slot.body = model.body_id_of(k);
            slot.joint.clone_from(&model.joints[k].joint.name);
            slot.force = self.drive_force(j, k);
        }
        Ok(())
    }

    /// Power delivered by the prescribed-motion drives, W:
    /// `Σ_j τ_j dq_j/dt` with the drive forces of
    /// [`drive_forces`](Self::drive_forces) (same errors).
    pub fn drive_power(&self) -> Result<f64, Error> {
        let model = self.kin.model;
        self.check_prescribed_rows()?;
        Ok(model
            .topology
            .prescribed
            .iter()
            .enumerate()
            .map(|(j, &k)| self.drive_force(j, k) * self.kin.stage().joint_sample[k].velocity)
            .sum())
    }

    /// A row written by hand without its prescribed-rate coefficients
    /// leaves its share of the drive forces unknown: refuse, naming it.
    fn check_prescribed_rows(&self) -> Result<(), Error> {
        if self.buf.np == 0 {
            return Ok(());
        }
        let unknown = (0..self.buf.m).find(|&i| self.buf.by_hand[i] && !self.buf.declared[i]);
        if let Some(i) = unknown {
            let k = self.set.row_owner[i];
            return Err(ConstraintError::InvalidDefinition {
                constraint: self.set.constraints[k].name().to_owned(),
                reason: format!(
                    "row {i} was written by hand (a_row_mut / b_mut) without its coefficients \
                     of the prescribed joints' rates (prescribed_row_mut): the drive forces \
                     would miss its constraint force"
                ),
            }
            .into());
        }
        Ok(())
    }

    /// Drive force of prescribed joint `j` (body `k`): the tree's inverse
    /// dynamics at the constrained du/dt, less the constraint forces on the
    /// coordinate.
    fn drive_force(&self, j: usize, k: usize) -> f64 {
        let d = self.tree;
        let net = d.drive_wrench[k] - d.external[k];
        let tree = self.kin.stage().joint_axis[k].dot(&net) - d.prescribed_joint_forces[k];
        let np = self.buf.np;
        let reaction: f64 = (0..self.buf.m)
            .map(|i| self.buf.lambda[i] * self.buf.ap[i * np + j])
            .sum();
        tree - reaction
    }
}
