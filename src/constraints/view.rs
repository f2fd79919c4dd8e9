//! The read-only view of one evaluation of the constrained equations.

use nalgebra::{DMatrix, DMatrixView};

use super::elimination::coeff;
use super::reactions::Reaction;
use super::workspace::Buffers;
use super::{ConstraintError, ConstraintSet};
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
}
