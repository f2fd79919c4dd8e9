//! The buffers of the constrained equations, sized once per
//! [`ConstraintSet`] so that an evaluation allocates nothing.

use super::{ConstraintError, ConstraintSet};
use crate::error::Error;
use crate::model::Model;
use crate::workspace::Workspace;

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
    /// Number of prescribed joints, and the coefficients of their rates in
    /// every row (m x np, row-major): the part of `b` that is
    /// `Σ_j ap_ij dq_j/dt`, whose pairing with `λ` is the constraint's
    /// generalized force on each prescribed coordinate.
    pub np: usize,
    pub ap: Vec<f64>,
    /// Rows written by hand (`a_row_mut`, `b_mut`) and rows whose
    /// prescribed-rate coefficients were given (`prescribed_row_mut`).
    pub by_hand: Vec<bool>,
    pub declared: Vec<bool>,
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
        let np = model.num_prescribed();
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
            np,
            ap: zeros(mul(m, np)?)?,
            by_hand: vec![false; m],
            declared: vec![false; m],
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
