//! Projection of a state onto the constraints: Newton's method on the
//! position constraints `f(q, t) = 0`, then the speeds onto `A u + b = 0`.
//!
//! Newton step (minimum norm in the speed metric):
//!
//! ```text
//! δu = −A_hᵀ (A_h A_hᵀ)⁻¹ f,      q ← q ⊕ δu
//! ```
//!
//! where `A_h` are the holonomic rows of `A` (`df/dt = A_h u` exactly, so
//! `A_h δu` is the first-order change of `f` when q moves along `δu`) and
//! `q ⊕ δu` integrates the kinematic equations exactly over a unit time at
//! constant `δu`: joint angles and displacements add, free translations add,
//! quaternions turn by `q ← q ⊗ exp(δω / 2)`, a planar joint moves by the
//! exponential of SE(2). Convergence is quadratic; a
//! rank-deficient `A_h` (redundant closures) is reported, not papered over.
//!
//! Speeds: `u ← u − Aᵀ (A Aᵀ)⁻¹ (A u + b)`, the nearest speeds (in the
//! Euclidean norm of u) that satisfy the velocity constraints exactly.

use super::elimination::{eliminate, fill_rows};
use super::newton::{NewtonChart, NewtonStep, NewtonStop, max_abs};
use super::workspace::Buffers;
use super::{ConstraintError, ConstraintSet, ConstraintWorkspace};
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::math::dense::{cholesky_in_place, cholesky_solve};
use crate::model::EvalError;
use crate::model::{Model, check_len};

/// `q ← q ⊕ δu`: moves q along the speeds `du` (see the module docs), joint
/// by joint (each kind's retraction is in its file of [`crate::model::joint`]).
pub(crate) fn retract(model: &Model, q: &mut [f64], du: &[f64]) {
    for j in &model.joints {
        if j.nq > 0 {
            j.retract(q, du);
        }
    }
}

/// The position errors of every holonomic row into `buf.f`.
pub(crate) fn position_errors_into(
    set: &ConstraintSet,
    kin: &Kinematics<'_>,
    buf: &mut Buffers,
) -> Result<(), Error> {
    let mut at = 0;
    for con in &set.constraints {
        let h = con.holonomic_rows();
        if h == 0 {
            continue;
        }
        con.position_error(kin, &mut buf.f[at..at + h])?;
        if buf.f[at..at + h].iter().any(|x| !x.is_finite()) {
            return Err(ConstraintError::NonFinite {
                constraint: con.name().to_owned(),
                what: "position error",
                t: kin.time(),
            }
            .into());
        }
        at += h;
    }
    Ok(())
}

/// A Newton tolerance must be finite and positive.
fn check_tol(context: &str, tol: f64) -> Result<(), Error> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(Error::Eval(EvalError::InvalidParameter {
            context: context.into(),
            name: "tol",
            value: tol,
            reason: "the tolerance must be finite and positive",
        }));
    }
    Ok(())
}

/// Relative pivot of the Gram matrices' Cholesky factor, relative to the
/// row's own squared norm: a row that is a combination of earlier ones to
/// [`RANK_TOLERANCE`] (1e-10) leaves a pivot of its square.
const GRAM_RTOL: f64 = 1e-20;

/// Solves `(A_S A_Sᵀ) y = r` for the rows `S` of `A` (`rows`: global row
/// indices, or all rows for `None`) and writes `−A_Sᵀ y` into `buf.du`.
/// `r` is in `buf.tmp[..|S|]`.
pub(super) fn min_norm_correction(
    set: &ConstraintSet,
    buf: &mut Buffers,
    rows: Option<&[usize]>,
    t: f64,
) -> Result<(), Error> {
    factor_gram(set, buf, rows, t)?;
    apply_min_norm_correction(buf, rows);
    Ok(())
}

/// Forms `A_S A_Sᵀ` in `buf.gram` and factors it (Cholesky) in place;
/// [`ConstraintError::Redundant`] names a dependent row.
fn factor_gram(
    set: &ConstraintSet,
    buf: &mut Buffers,
    rows: Option<&[usize]>,
    t: f64,
) -> Result<(), Error> {
    let n = buf.n;
    let s = rows.map_or(buf.m, <[usize]>::len);
    let row = |i: usize| rows.map_or(i, |r| r[i]);
    for i in 0..s {
        for j in 0..=i {
            let (ri, rj) = (row(i), row(j));
            let a_i = &buf.a[ri * n..(ri + 1) * n];
            let a_j = &buf.a[rj * n..(rj + 1) * n];
            let v: f64 = a_i.iter().zip(a_j).map(|(x, y)| x * y).sum();
            buf.gram[i * s + j] = v;
            buf.gram[j * s + i] = v;
        }
    }
    let gram = &mut buf.gram[..s * s];
    cholesky_in_place(gram, s, GRAM_RTOL).map_err(|(index, v)| {
        let diag = gram[index * s + index];
        let (constraint, local) = set.owner(row(index));
        Error::from(ConstraintError::Redundant {
            constraint,
            row: local,
            pivot: if diag > 0.0 { v / diag } else { v },
            t,
        })
    })?;
    Ok(())
}

/// With `buf.gram` factored by [`factor_gram`] for the same rows, solves
/// `(A_S A_Sᵀ) y = r` (`r` in `buf.tmp`) and writes `−A_Sᵀ y` into `buf.du`.
fn apply_min_norm_correction(buf: &mut Buffers, rows: Option<&[usize]>) {
    let n = buf.n;
    let s = rows.map_or(buf.m, <[usize]>::len);
    let row = |i: usize| rows.map_or(i, |r| r[i]);
    cholesky_solve(&buf.gram[..s * s], s, &mut buf.tmp[..s]);
    buf.du.iter_mut().for_each(|x| *x = 0.0);
    for i in 0..s {
        let (y, ri) = (buf.tmp[i], row(i));
        for (d, a) in buf.du.iter_mut().zip(&buf.a[ri * n..(ri + 1) * n]) {
            *d -= a * y;
        }
    }
}

impl ConstraintSet {
    /// The position errors `f(q, t)` of the holonomic rows (in the order of
    /// the constraints) into `out` (length [`holonomic_rows`](Self::holonomic_rows)).
    pub fn position_errors(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        out: &mut [f64],
    ) -> Result<(), Error> {
        check_len("position errors", self.holonomic_rows(), out.len())?;
        self.check_model(model)?;
        ws.check(self)?;
        let ConstraintWorkspace { ws: tree, buf, .. } = ws;
        let kin = model.kinematics(tree, t, q, &buf.zeros)?;
        position_errors_into(self, &kin, buf)?;
        out.copy_from_slice(&buf.f);
        Ok(())
    }

    /// Largest position error `|f_i(q, t)|` (m or rad) and the constraint
    /// it belongs to (`None` without holonomic rows).
    pub fn position_residual(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
    ) -> Result<(f64, Option<usize>), Error> {
        self.check_model(model)?;
        ws.check(self)?;
        let ConstraintWorkspace { ws: tree, buf, .. } = ws;
        let kin = model.kinematics(tree, t, q, &buf.zeros)?;
        position_errors_into(self, &kin, buf)?;
        let (i, v) = max_abs(&buf.f);
        Ok((
            v,
            (!buf.f.is_empty()).then(|| self.row_owner[self.holonomic[i]]),
        ))
    }

    /// Largest velocity-constraint residual `|A u + b|` and its constraint
    /// (`None` without rows).
    pub fn velocity_residual(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<(f64, Option<usize>), Error> {
        self.check_model(model)?;
        ws.check(self)?;
        let ConstraintWorkspace { ws: tree, buf, .. } = ws;
        let kin = model.kinematics(tree, t, q, u)?;
        fill_rows(self, &kin, buf)?;
        let n = buf.n;
        for i in 0..buf.m {
            let row = &buf.a[i * n..(i + 1) * n];
            buf.tmp[i] = row.iter().zip(u).map(|(a, x)| a * x).sum::<f64>() + buf.b[i];
        }
        let (i, v) = max_abs(&buf.tmp);
        Ok((v, (buf.m > 0).then(|| self.row_owner[i])))
    }

    /// Newton's method on the position constraints: moves `q` (in place)
    /// until every position error is at most `tol` (m or rad; 1e-12 suits
    /// metre-scale models) or the correction falls below the resolution of
    /// q (4 ulp of its largest entry: the errors left are then round-off),
    /// and returns the iterations taken. Quaternions stay unit.
    ///
    /// Errors: [`ConstraintError::Redundant`] if the holonomic rows are
    /// rank deficient at an iterate, [`ConstraintError::AssemblyFailed`]
    /// (naming the constraint with the largest error) if the errors stop
    /// decreasing or [`MAX_NEWTON_ITERATIONS`](super::MAX_NEWTON_ITERATIONS) pass, and the errors of the
    /// kinematics.
    pub fn project_positions(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &mut [f64],
        tol: f64,
    ) -> Result<usize, Error> {
        self.check_model(model)?;
        ws.check(self)?;
        check_len("q", model.nq(), q.len())?;
        check_tol("project_positions", tol)?;
        if self.holonomic_rows() == 0 {
            return Ok(0);
        }
        self.newton_positions(
            model,
            ws,
            t,
            q,
            NewtonStep::MinimumNorm,
            NewtonChart::Incremental,
            NewtonStop::Tolerance(tol),
        )
    }

    /// Projects `u` (in place) onto `A(q, t) u + b(q, t) = 0`:
    /// `u ← u − Aᵀ (A Aᵀ)⁻¹ (A u + b)`, then once more from the new
    /// residual (iterative refinement): the normal equations square the
    /// rows' condition number, so one pass can leave a residual well above
    /// round-off (2e-13 m/s measured on a tilted two-wheel cart); the
    /// second pass brings it to round-off.
    /// Errors: [`ConstraintError::Redundant`] for rank-deficient rows.
    pub fn project_speeds(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &mut [f64],
    ) -> Result<(), Error> {
        self.check_model(model)?;
        ws.check(self)?;
        check_len("u", model.nu(), u.len())?;
        let m = self.rows();
        if m == 0 {
            return Ok(());
        }
        let ConstraintWorkspace { ws: tree, buf, .. } = ws;
        let kin = model.kinematics(tree, t, q, u)?;
        fill_rows(self, &kin, buf)?;
        // Factored first: redundant rows are refused even when u already
        // satisfies them. Both passes use the one factor.
        factor_gram(self, buf, None, t)?;
        let n = buf.n;
        for pass in 0..2 {
            for i in 0..m {
                let row = &buf.a[i * n..(i + 1) * n];
                buf.tmp[i] = row.iter().zip(u.iter()).map(|(a, x)| a * x).sum::<f64>() + buf.b[i];
            }
            if pass > 0 && buf.tmp[..m].iter().all(|&r| r == 0.0) {
                break;
            }
            apply_min_norm_correction(buf, None);
            for (x, d) in u.iter_mut().zip(&buf.du) {
                *x += d;
            }
        }
        Ok(())
    }

    /// Solves the velocity constraints for the dependent speeds, keeping the
    /// independent ones: `u_d = A_dr u_i + e` in place, with the split of
    /// the workspace (named by
    /// [`ConstraintWorkspace::set_dependent_speeds`], or automatic). Use it
    /// to set a state from chosen independent speeds.
    pub fn complete_speeds(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &mut [f64],
    ) -> Result<(), Error> {
        self.check_model(model)?;
        ws.check(self)?;
        check_len("u", model.nu(), u.len())?;
        let ConstraintWorkspace {
            ws: tree,
            buf,
            allowed,
            ..
        } = ws;
        let kin = model.kinematics(tree, t, q, u)?;
        fill_rows(self, &kin, buf)?;
        eliminate(self, buf, allowed.as_deref(), t)?;
        let w = buf.n + 2;
        for k in 0..buf.m {
            // Row k of E: u_dep[k] + Σ_j E[k][i_j] u_i_j + E[k][n] = 0.
            let mut v = -buf.e[k * w + buf.n];
            for &j in &buf.indep {
                v -= buf.e[k * w + j] * u[j];
            }
            u[buf.dep[k]] = v;
        }
        Ok(())
    }

    /// Newton's method on the position constraints moving only the named
    /// `dependent` directions (speed indices, one per holonomic row: a
    /// joint coordinate, or a free joint's translation or rotation
    /// component), so that the other coordinates keep their values (a
    /// bicycle's lean and steer stay as set while its pitch and height
    /// adjust). Returns the iterations. Errors: as
    /// [`project_positions`](Self::project_positions), plus
    /// [`ConstraintError::SingularJacobian`] if the named directions cannot
    /// change the errors, [`ConstraintError::InvalidSplit`] for a wrong list.
    pub fn complete_positions(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &mut [f64],
        dependent: &[usize],
        tol: f64,
    ) -> Result<usize, Error> {
        self.check_model(model)?;
        ws.check(self)?;
        check_len("q", model.nq(), q.len())?;
        let h = self.holonomic_rows();
        if dependent.len() != h || dependent.iter().any(|&d| d >= model.nu()) {
            return Err(ConstraintError::InvalidSplit {
                what: "dependent coordinates",
                reason: format!(
                    "{} directions named for {h} holonomic rows, each below nu = {}",
                    dependent.len(),
                    model.nu()
                ),
            }
            .into());
        }
        check_tol("complete_positions", tol)?;
        self.newton_positions(
            model,
            ws,
            t,
            q,
            NewtonStep::Along(dependent),
            NewtonChart::Incremental,
            NewtonStop::Tolerance(tol),
        )
    }

    /// Checks that `(q, u)` satisfies the constraints: every position error
    /// at most `position_tol` and every velocity residual at most
    /// `velocity_tol`. Errors: [`ConstraintError::Violated`] naming the
    /// constraint with the largest residual.
    #[allow(clippy::too_many_arguments)]
    pub fn check_state(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        position_tol: f64,
        velocity_tol: f64,
    ) -> Result<(), Error> {
        let (res, owner) = self.position_residual(model, ws, t, q)?;
        if let Some(k) = owner.filter(|_| res.is_nan() || res > position_tol) {
            return Err(ConstraintError::Violated {
                constraint: self.constraints[k].name().to_owned(),
                level: "position",
                residual: res,
                tolerance: position_tol,
            }
            .into());
        }
        let (res, owner) = self.velocity_residual(model, ws, t, q, u)?;
        if let Some(k) = owner.filter(|_| res.is_nan() || res > velocity_tol) {
            return Err(ConstraintError::Violated {
                constraint: self.constraints[k].name().to_owned(),
                level: "velocity",
                residual: res,
                tolerance: velocity_tol,
            }
            .into());
        }
        Ok(())
    }

    /// The assembly helper: puts a user's guess `(q, u)` on the constraints
    /// in place and returns the Newton iterations taken. The quaternions are
    /// normalized, the positions projected by Newton to `tol`
    /// ([`project_positions`](Self::project_positions)), and then the
    /// independent speeds are kept as the user set them while the dependent
    /// ones are solved for ([`complete_speeds`](Self::complete_speeds)),
    /// with the workspace's split: the dependent speeds named by
    /// [`ConstraintWorkspace::set_dependent_speeds`], or else those chosen by
    /// complete pivoting at the assembled configuration. (To remove drift
    /// by the smallest change of all the speeds instead, use
    /// [`project_speeds`](Self::project_speeds), as [`Projector`](super::Projector) does.)
    #[allow(clippy::too_many_arguments)]
    pub fn assemble(
        &self,
        model: &Model,
        ws: &mut ConstraintWorkspace,
        t: f64,
        q: &mut [f64],
        u: &mut [f64],
        tol: f64,
    ) -> Result<usize, Error> {
        model.normalize_quaternions(q)?;
        let it = self.project_positions(model, ws, t, q, tol)?;
        self.complete_speeds(model, ws, t, q, u)?;
        Ok(it)
    }
}
