//! Kane's equations with dependent speeds: the projection
//! `(Nᵀ M N) du_i/dt = Nᵀ (F − C − M w)` of the tree's equations, the full
//! du/dt and the multipliers (see the [module docs](super) for the
//! equations). The tree's terms come from the kinematics and equations
//! stages of the evaluation pipeline alone: the tree's own `M` is never
//! factored, so it may be singular where `Nᵀ M N` is not (a body without
//! inertia of its own inside a loop).

use super::elimination::{coeff, eliminate, fill_rows};
use super::view::ConstrainedDynamics;
use super::workspace::{Buffers, ConstraintWorkspace};
use super::{ConstraintError, ConstraintSet};
use crate::algorithms::pipeline::{self, check_overflow};
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::math::PIVOT_RTOL;
use crate::math::dense::{cholesky_in_place, cholesky_solve};
use crate::model::{Model, check_len};
use crate::workspace::DynamicsBuffers;

/// The reduced equations `(Nᵀ M N) du_i/dt = Nᵀ (F − C − M w)`, the full
/// du/dt and the multipliers.
///
/// `tree` holds the outputs of the equations stage: `M` (both triangles),
/// `F` and `C`.
pub(crate) fn kane_solve(
    model: &Model,
    tree: &DynamicsBuffers,
    buf: &mut Buffers,
) -> Result<(), Error> {
    let (n, m) = (buf.n, buf.m);
    let p = n - m;
    let w = n + 2;
    let mm = &tree.mass_matrix;
    for i in 0..n {
        buf.forces[i] = tree.active[i] + buf.extra[i] - tree.bias[i];
    }
    buf.rhs.copy_from_slice(&buf.forces);
    // − M w, w_d = g = −E[:, n+1].
    for k in 0..m {
        let g = -buf.e[k * w + n + 1];
        if g != 0.0 {
            let col = buf.dep[k];
            for i in 0..n {
                buf.rhs[i] -= mm[(i, col)] * g;
            }
        }
    }
    // M N, column by column.
    for j in 0..p {
        let ij = buf.indep[j];
        let col = &mut buf.mn[j * n..(j + 1) * n];
        for i in 0..n {
            col[i] = mm[(i, ij)];
        }
        for k in 0..m {
            let ck = -buf.e[k * w + ij];
            if ck != 0.0 {
                let dk = buf.dep[k];
                for i in 0..n {
                    col[i] += mm[(i, dk)] * ck;
                }
            }
        }
    }
    // Nᵀ (M N) and Nᵀ rhs.
    for j in 0..p {
        for l in 0..p {
            let col = &buf.mn[l * n..(l + 1) * n];
            let mut s = col[buf.indep[j]];
            for k in 0..m {
                s += coeff(buf, k, j) * col[buf.dep[k]];
            }
            buf.mr[j * p + l] = s;
        }
        let mut s = buf.rhs[buf.indep[j]];
        for k in 0..m {
            s += coeff(buf, k, j) * buf.rhs[buf.dep[k]];
        }
        buf.red[j] = s;
    }
    // Exact symmetry (the two triangles differ by round-off).
    for j in 0..p {
        for l in 0..j {
            let v = 0.5 * (buf.mr[j * p + l] + buf.mr[l * p + j]);
            buf.mr[j * p + l] = v;
            buf.mr[l * p + j] = v;
        }
    }
    buf.chol.copy_from_slice(&buf.mr);
    cholesky_in_place(&mut buf.chol, p, PIVOT_RTOL).map_err(|(index, pivot)| {
        ConstraintError::ReducedMassNotPositiveDefinite {
            index,
            speed: model.speed_names[buf.indep[index]].clone(),
            pivot,
        }
    })?;
    cholesky_solve(&buf.chol, p, &mut buf.red);
    for j in 0..p {
        buf.udot[buf.indep[j]] = buf.red[j];
    }
    for k in 0..m {
        let mut s = -buf.e[k * w + n + 1];
        for j in 0..p {
            s += coeff(buf, k, j) * buf.red[j];
        }
        buf.udot[buf.dep[k]] = s;
    }
    // λ = Rᵀ s_d, s = M du/dt − (F + extra − C).
    buf.lambda.iter_mut().for_each(|x| *x = 0.0);
    for k in 0..m {
        let dk = buf.dep[k];
        let mut s = -buf.forces[dk];
        for i in 0..n {
            s += mm[(dk, i)] * buf.udot[i];
        }
        for i in 0..m {
            buf.lambda[i] += buf.r[k * m + i] * s;
        }
    }
    Ok(())
}

impl ConstraintSet {
    /// Evaluates the constrained equations of motion at `(t, q, u)` and
    /// writes du/dt (all `nu` speeds) into `udot`. The allocation-free hot
    /// path. `u` should satisfy `A u + b = 0` (the equations enforce only
    /// its derivative).
    ///
    /// Errors: those of [`Model::kinematics`], a force element's error,
    /// [`EvalError::WorkspaceTooLarge`](crate::EvalError::WorkspaceTooLarge)
    /// for the dense nu x nu storage, a constraint's error,
    /// [`ConstraintError::Redundant`] / [`ConstraintError::Inconsistent`] /
    /// [`ConstraintError::SingularJacobian`] at a rank-deficient Jacobian,
    /// [`ConstraintError::NonFinite`], and
    /// [`ConstraintError::ReducedMassNotPositiveDefinite`].
    pub fn udot(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), Error> {
        check_len("du/dt", model.nu(), udot.len())?;
        let (_, _, buf) = evaluate_into(self, model, ws, t, q, u)?;
        udot.copy_from_slice(&buf.udot);
        Ok(())
    }

    /// The state derivative `(dq/dt, du/dt)` of the constrained system.
    #[allow(clippy::too_many_arguments)]
    pub fn state_derivative(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        qdot: &mut [f64],
        udot: &mut [f64],
    ) -> Result<(), Error> {
        model.qdot(q, u, qdot)?;
        self.udot(model, ws, t, q, u, udot)
    }

    /// Evaluates the constrained equations at `(t, q, u)` and returns a view
    /// of the results: du/dt, the split of the speeds, `A_dr`, the
    /// constrained mass matrix, the multipliers and reactions.
    pub fn evaluate<'a>(
        &'a self,
        model: &'a Model,
        ws: &'a mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<ConstrainedDynamics<'a>, Error> {
        let (kin, tree, buf) = evaluate_into(self, model, ws, t, q, u)?;
        Ok(ConstrainedDynamics {
            set: self,
            kin,
            tree,
            buf,
        })
    }
}

/// Kinematics, rows, elimination and the reduced solve into `ws`: the
/// kinematics and equations stages of the tree, never its solve.
fn evaluate_into<'a>(
    set: &ConstraintSet,
    model: &'a Model,
    ws: &'a mut ConstraintWorkspace,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(Kinematics<'a>, &'a DynamicsBuffers, &'a Buffers), Error> {
    set.check_model(model)?;
    ws.check(set)?;
    let ConstraintWorkspace {
        ws: tree,
        buf,
        allowed,
        ..
    } = ws;
    pipeline::kinematics(model, tree, t, q, u)?;
    pipeline::equations(model, tree)?;
    pipeline::symmetrize(tree);
    let kin = Kinematics {
        model,
        buf: &tree.kin,
    };
    fill_rows(set, &kin, buf)?;
    eliminate(set, buf, allowed.as_deref(), t)?;
    kane_solve(model, &tree.dynamics, buf)?;
    check_overflow(model, &buf.udot, t)?;
    if buf.np > 0 {
        // The drives' share of the tree's inertia and applied loads at the
        // constrained du/dt (O(n), only with prescribed joints); the view
        // adds the constraint forces on the prescribed coordinates.
        tree.dynamics.udot.copy_from_slice(&buf.udot);
        pipeline::accelerations(model, tree);
        pipeline::drive_forces(model, tree);
    }
    let tree = &*tree;
    let kin = Kinematics {
        model,
        buf: &tree.kin,
    };
    Ok((kin, &tree.dynamics, buf))
}
