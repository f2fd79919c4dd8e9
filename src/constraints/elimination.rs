//! The constraint rows `A u + b = 0` at a state and the split of the speeds
//! by Gauss–Jordan elimination of the row-equilibrated `[A | b | c]` with
//! complete pivoting (see the [module docs](super)).

use super::workspace::Buffers;
use super::{ConstraintError, ConstraintRows, ConstraintSet};
use crate::error::Error;
use crate::kinematics::Kinematics;

/// Relative pivot below which the (row-equilibrated) constraint Jacobian is
/// taken as rank deficient: each row is scaled to a largest entry of 1, so
/// a pivot of 1e-10 means the row is a combination of the others to ten
/// digits, and the dependent speeds would be amplified 1e10 times.
pub const RANK_TOLERANCE: f64 = 1e-10;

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
    buf.ap.iter_mut().for_each(|x| *x = 0.0);
    buf.by_hand.iter_mut().for_each(|x| *x = false);
    buf.declared.iter_mut().for_each(|x| *x = false);
    let np = buf.np;
    for (k, con) in set.constraints.iter().enumerate() {
        let (r0, r1) = (set.row_offset[k], set.row_offset[k + 1]);
        let mut rows = ConstraintRows {
            nu: n,
            a: &mut buf.a[r0 * n..r1 * n],
            b: &mut buf.b[r0..r1],
            bias: &mut buf.c[r0..r1],
            np,
            prescribed: &mut buf.ap[r0 * np..r1 * np],
            by_hand: &mut buf.by_hand[r0..r1],
            declared: &mut buf.declared[r0..r1],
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
pub(crate) fn coeff(buf: &Buffers, k: usize, j: usize) -> f64 {
    -buf.e[k * (buf.n + 2) + buf.indep[j]]
}
