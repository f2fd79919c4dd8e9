//! Kane's equations with dependent speeds: the split of the speeds by
//! Gauss–Jordan elimination with complete pivoting, the projection
//! `(Nᵀ M N) du_i/dt = Nᵀ (F − C − M w)`, and the multipliers (see the
//! [module docs](super) for the equations).

use nalgebra::DMatrixView;

use super::reactions::Reaction;
use super::{ConstraintError, ConstraintRows, ConstraintSet};
use crate::equations::Dynamics;
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::{Model, check_len};
use crate::workspace::Workspace;

/// Relative pivot below which the (row-equilibrated) constraint Jacobian is
/// taken as rank deficient: each row is scaled to a largest entry of 1, so
/// a pivot of 1e-10 means the row is a combination of the others to ten
/// digits, and the dependent speeds would be amplified 1e10 times.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Relative pivot threshold of the constrained mass matrix's Cholesky factor.
const CHOLESKY_RTOL: f64 = 1e-13;

/// Buffers for evaluating a [`ConstraintSet`] on its model: the model's
/// [`Workspace`] plus the constraint rows, the elimination and the reduced
/// equations, all sized once so that an evaluation allocates nothing.
#[derive(Debug, Clone)]
pub struct ConstraintWorkspace {
    pub(crate) ws: Workspace,
    pub(crate) buf: Buffers,
    /// User-named dependent speeds (`true` = dependent), if any.
    pub(crate) allowed: Option<Vec<bool>>,
    set_id: u64,
}

#[derive(Debug, Clone)]
pub(crate) struct Buffers {
    pub n: usize,
    pub m: usize,
    /// A (m x n, row-major), b, c.
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    /// Elimination: E = R [A | b | c] (m x (n + 2), row-major), R (m x m).
    pub e: Vec<f64>,
    pub r: Vec<f64>,
    /// Dependent speed of each pivot; independent speeds in increasing order.
    pub dep: Vec<usize>,
    pub indep: Vec<usize>,
    pub is_dep: Vec<bool>,
    /// Original row of each pivot row.
    pub row_id: Vec<usize>,
    pub zeros: Vec<f64>,
    /// −C (the generalized inertia forces at du/dt = 0).
    pub fstar0: Vec<f64>,
    /// Right-hand side F + extra − C − M w, then scratch.
    pub rhs: Vec<f64>,
    /// F + extra − C.
    pub forces: Vec<f64>,
    /// M N (n x p, column j contiguous).
    pub mn: Vec<f64>,
    /// Nᵀ M N (p x p) and its Cholesky factor.
    pub mr: Vec<f64>,
    pub chol: Vec<f64>,
    pub red: Vec<f64>,
    pub udot: Vec<f64>,
    pub lambda: Vec<f64>,
    /// Generalized forces added to the model's (inputs).
    pub extra: Vec<f64>,
    /// Position errors (h), Gram matrix (m x m) and scratch for projections.
    pub f: Vec<f64>,
    pub gram: Vec<f64>,
    pub tmp: Vec<f64>,
    pub du: Vec<f64>,
}

/// A zero vector of `len` entries, or a typed error instead of an abort.
pub(crate) fn zeros(len: usize) -> Result<Vec<f64>, Error> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| ConstraintError::InvalidDefinition {
            constraint: String::new(),
            reason: format!("cannot allocate {len} entries for the constraint workspace"),
        })?;
    v.resize(len, 0.0);
    Ok(v)
}

impl ConstraintWorkspace {
    /// Buffers for `set` on `model` (the split of the speeds automatic).
    pub fn new(model: &Model, set: &ConstraintSet) -> Result<ConstraintWorkspace, Error> {
        set.check_model(model)?;
        let (n, m, h) = (model.nu(), set.rows(), set.holonomic_rows());
        let p = n - m;
        let mul = |a: usize, b: usize| {
            a.checked_mul(b).ok_or(ConstraintError::InvalidDefinition {
                constraint: String::new(),
                reason: "the constraint workspace's size overflows".into(),
            })
        };
        let buf = Buffers {
            n,
            m,
            a: zeros(mul(m, n)?)?,
            b: zeros(m)?,
            c: zeros(m)?,
            e: zeros(mul(m, n + 2)?)?,
            r: zeros(mul(m, m)?)?,
            dep: vec![0; m],
            indep: vec![0; p],
            is_dep: vec![false; n],
            row_id: vec![0; m],
            zeros: zeros(n)?,
            fstar0: zeros(n)?,
            rhs: zeros(n)?,
            forces: zeros(n)?,
            mn: zeros(mul(n, p)?)?,
            mr: zeros(mul(p, p)?)?,
            chol: zeros(mul(p, p)?)?,
            red: zeros(p)?,
            udot: zeros(n)?,
            lambda: zeros(m)?,
            extra: zeros(n)?,
            f: zeros(h)?,
            gram: zeros(mul(m, m)?)?,
            tmp: zeros(m)?,
            du: zeros(n)?,
        };
        Ok(ConstraintWorkspace {
            ws: Workspace::new(model),
            buf,
            allowed: None,
            set_id: set.id,
        })
    }

    /// Names the dependent speeds (`set.rows()` distinct speed indices), or
    /// returns to the automatic choice with `None`. With named speeds a
    /// singular `A_d` is reported as [`ConstraintError::SingularJacobian`].
    pub fn set_dependent_speeds(&mut self, dependent: Option<&[usize]>) -> Result<(), Error> {
        let Some(list) = dependent else {
            self.allowed = None;
            return Ok(());
        };
        let invalid = |reason: String| ConstraintError::InvalidSplit {
            what: "dependent speeds",
            reason,
        };
        let (n, m) = (self.buf.n, self.buf.m);
        if list.len() != m {
            return Err(invalid(format!(
                "{} speeds named, the constraints have {m} rows",
                list.len()
            ))
            .into());
        }
        let mut flags = vec![false; n];
        for &s in list {
            if s >= n {
                return Err(invalid(format!("speed {s} is out of range (nu = {n})")).into());
            }
            if flags[s] {
                return Err(invalid(format!("speed {s} is named twice")).into());
            }
            flags[s] = true;
        }
        self.allowed = Some(flags);
        Ok(())
    }

    /// Generalized forces (one per speed; N or N m) added to the model's
    /// force elements in every evaluation until changed: inputs for
    /// control and linearization. Zero when the workspace is created.
    pub fn generalized_forces_mut(&mut self) -> &mut [f64] {
        &mut self.buf.extra
    }

    pub(crate) fn check(&self, set: &ConstraintSet) -> Result<(), Error> {
        if self.set_id != set.id {
            return Err(ConstraintError::Mismatch.into());
        }
        Ok(())
    }
}

/// Writes every constraint's rows of A, b and c at the state of `kin`.
pub(crate) fn fill_rows(
    set: &ConstraintSet,
    kin: &Kinematics<'_>,
    buf: &mut Buffers,
) -> Result<(), Error> {
    let n = buf.n;
    buf.a.iter_mut().for_each(|x| *x = 0.0);
    buf.b.iter_mut().for_each(|x| *x = 0.0);
    buf.c.iter_mut().for_each(|x| *x = 0.0);
    for (k, con) in set.constraints.iter().enumerate() {
        let (r0, r1) = (set.row_offset[k], set.row_offset[k + 1]);
        let mut rows = ConstraintRows {
            nu: n,
            a: &mut buf.a[r0 * n..r1 * n],
            b: &mut buf.b[r0..r1],
            bias: &mut buf.c[r0..r1],
        };
        con.velocity_rows(kin, &mut rows)?;
        let non_finite = |v: &[f64]| v.iter().any(|x| !x.is_finite());
        let what = if non_finite(&buf.a[r0 * n..r1 * n]) {
            Some("Jacobian")
        } else if non_finite(&buf.b[r0..r1]) {
            Some("velocity term b")
        } else if non_finite(&buf.c[r0..r1]) {
            Some("acceleration bias")
        } else {
            None
        };
        if let Some(what) = what {
            return Err(ConstraintError::NonFinite {
                constraint: con.name().to_owned(),
                what,
                t: kin.time(),
            }
            .into());
        }
    }
    Ok(())
}

/// Gauss–Jordan elimination of the row-equilibrated `[A | b | c]` with
/// complete pivoting (over the `allowed` columns if given): picks the
/// dependent speeds and leaves `E = A_d⁻¹ [A | b | c]`, `R = A_d⁻¹`.
pub(crate) fn eliminate(
    set: &ConstraintSet,
    buf: &mut Buffers,
    allowed: Option<&[bool]>,
    t: f64,
) -> Result<(), Error> {
    let (n, m) = (buf.n, buf.m);
    let w = n + 2;
    let (e, r) = (&mut buf.e, &mut buf.r);
    let mut b_scale = 0.0f64;
    for i in 0..m {
        let row = &buf.a[i * n..(i + 1) * n];
        let amax = row.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        let s = if amax > 0.0 { 1.0 / amax } else { 1.0 };
        for j in 0..n {
            e[i * w + j] = row[j] * s;
        }
        e[i * w + n] = buf.b[i] * s;
        e[i * w + n + 1] = buf.c[i] * s;
        b_scale = b_scale.max((buf.b[i] * s).abs());
        r[i * m..(i + 1) * m].iter_mut().for_each(|x| *x = 0.0);
        r[i * m + i] = s;
        buf.row_id[i] = i;
    }
    buf.is_dep.iter_mut().for_each(|x| *x = false);
    for k in 0..m {
        // Largest remaining entry among rows k.. and free (allowed) columns.
        let (mut pi, mut pj, mut pv) = (k, usize::MAX, 0.0f64);
        for i in k..m {
            for j in 0..n {
                if buf.is_dep[j] || allowed.is_some_and(|a| !a[j]) {
                    continue;
                }
                let v = e[i * w + j].abs();
                if v > pv || pj == usize::MAX {
                    (pi, pj, pv) = (i, j, v);
                }
            }
        }
        if pv.is_nan() || pv <= RANK_TOLERANCE {
            return Err(rank_error(set, buf, k, pv, allowed.is_some(), b_scale, t));
        }
        if pi != k {
            for j in 0..w {
                e.swap(k * w + j, pi * w + j);
            }
            for j in 0..m {
                r.swap(k * m + j, pi * m + j);
            }
            buf.row_id.swap(k, pi);
        }
        buf.dep[k] = pj;
        buf.is_dep[pj] = true;
        let inv = 1.0 / e[k * w + pj];
        e[k * w..(k + 1) * w].iter_mut().for_each(|x| *x *= inv);
        r[k * m..(k + 1) * m].iter_mut().for_each(|x| *x *= inv);
        e[k * w + pj] = 1.0;
        for i in (0..m).filter(|&i| i != k) {
            let factor = e[i * w + pj];
            if factor == 0.0 {
                continue;
            }
            for j in 0..w {
                e[i * w + j] -= factor * e[k * w + j];
            }
            for j in 0..m {
                r[i * m + j] -= factor * r[k * m + j];
            }
            e[i * w + pj] = 0.0;
        }
    }
    let mut p = 0;
    for j in 0..n {
        if !buf.is_dep[j] {
            buf.indep[p] = j;
            p += 1;
        }
    }
    Ok(())
}

/// The typed error for a rank-deficient Jacobian at pivot `k`.
#[cold]
fn rank_error(
    set: &ConstraintSet,
    buf: &Buffers,
    k: usize,
    pivot: f64,
    named: bool,
    b_scale: f64,
    t: f64,
) -> Error {
    let (m, w) = (buf.m, buf.n + 2);
    if named {
        let (constraint, _) = set.owner(buf.row_id[k]);
        return ConstraintError::SingularJacobian {
            constraint,
            pivot,
            t,
        }
        .into();
    }
    // The remaining rows are combinations of the pivot rows; their
    // transformed b says whether A u + b = 0 still has a solution.
    let (mut worst, mut residual) = (k, 0.0f64);
    for i in k..m {
        let v = buf.e[i * w + buf.n].abs();
        if v > residual {
            (worst, residual) = (i, v);
        }
    }
    if residual > 1e-8 * (1.0 + b_scale) {
        let (constraint, row) = set.owner(buf.row_id[worst]);
        ConstraintError::Inconsistent {
            constraint,
            row,
            residual,
            t,
        }
        .into()
    } else {
        let (constraint, row) = set.owner(buf.row_id[k]);
        ConstraintError::Redundant {
            constraint,
            row,
            pivot,
            t,
        }
        .into()
    }
}

/// `A_dr` entry: coefficient of independent speed `j` in dependent speed `k`.
#[inline]
fn coeff(buf: &Buffers, k: usize, j: usize) -> f64 {
    -buf.e[k * (buf.n + 2) + buf.indep[j]]
}

/// The reduced equations `(Nᵀ M N) du_i/dt = Nᵀ (F − C − M w)`, the full
/// du/dt and the multipliers.
pub(crate) fn kane_solve(model: &Model, dv: &Dynamics<'_>, buf: &mut Buffers) -> Result<(), Error> {
    let (n, m) = (buf.n, buf.m);
    let p = n - m;
    let w = n + 2;
    let mm = dv.mass_matrix();
    let f = dv.generalized_active_forces();
    dv.generalized_inertia_forces(&buf.zeros, &mut buf.fstar0)?;
    for (i, fi) in f.iter().enumerate() {
        buf.forces[i] = fi + buf.extra[i] + buf.fstar0[i];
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
    cholesky(&buf.mr, &mut buf.chol, p).map_err(|(index, pivot)| {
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

/// Cholesky `M = L Lᵀ` of the p x p row-major `a` into `l` (lower triangle).
pub(crate) fn cholesky(a: &[f64], l: &mut [f64], p: usize) -> Result<(), (usize, f64)> {
    for j in 0..p {
        for i in j..p {
            let mut s = a[i * p + j];
            for k in 0..j {
                s -= l[i * p + k] * l[j * p + k];
            }
            if i == j {
                if s.is_nan() || s <= CHOLESKY_RTOL * a[j * p + j].abs() {
                    return Err((j, s));
                }
                l[j * p + j] = s.sqrt();
            } else {
                l[i * p + j] = s / l[j * p + j];
            }
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place.
pub(crate) fn cholesky_solve(l: &[f64], p: usize, x: &mut [f64]) {
    for i in 0..p {
        let mut s = x[i];
        for k in 0..i {
            s -= l[i * p + k] * x[k];
        }
        x[i] = s / l[i * p + i];
    }
    for i in (0..p).rev() {
        let mut s = x[i];
        for k in i + 1..p {
            s -= l[k * p + i] * x[k];
        }
        x[i] = s / l[i * p + i];
    }
}

impl ConstraintSet {
    /// Evaluates the constrained equations of motion at `(t, q, u)` and
    /// writes du/dt (all `nu` speeds) into `udot`. The allocation-free hot
    /// path. `u` should satisfy `A u + b = 0` (the equations enforce only
    /// its derivative).
    ///
    /// Errors: those of [`Model::dynamics`], a constraint's error,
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
        let (_, buf) = evaluate_into(self, model, ws, t, q, u)?;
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
        let (dynamics, buf) = evaluate_into(self, model, ws, t, q, u)?;
        Ok(ConstrainedDynamics {
            set: self,
            dynamics,
            buf,
        })
    }
}

/// Kinematics, rows, elimination and the reduced solve into `ws`.
fn evaluate_into<'a>(
    set: &ConstraintSet,
    model: &'a Model,
    ws: &'a mut ConstraintWorkspace,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(Dynamics<'a>, &'a Buffers), Error> {
    set.check_model(model)?;
    ws.check(set)?;
    let ConstraintWorkspace {
        ws: tree,
        buf,
        allowed,
        ..
    } = ws;
    let dv = model.dynamics(tree, t, q, u)?;
    fill_rows(set, &dv.kinematics(), buf)?;
    eliminate(set, buf, allowed.as_deref(), t)?;
    kane_solve(model, &dv, buf)?;
    Ok((dv, buf))
}

/// A read-only view of one evaluation of the constrained equations,
/// returned by [`ConstraintSet::evaluate`].
#[derive(Debug, Clone, Copy)]
pub struct ConstrainedDynamics<'a> {
    set: &'a ConstraintSet,
    dynamics: Dynamics<'a>,
    buf: &'a Buffers,
}

impl<'a> ConstrainedDynamics<'a> {
    /// The kinematics of the state.
    pub fn kinematics(&self) -> Kinematics<'a> {
        self.dynamics.kinematics()
    }

    /// The tree's dynamics at the state (mass matrix, generalized active
    /// forces): note that its du/dt and body accelerations are those of the
    /// *unconstrained* tree.
    pub fn tree_dynamics(&self) -> Dynamics<'a> {
        self.dynamics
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
