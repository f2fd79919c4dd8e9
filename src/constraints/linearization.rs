//! The exact linearization of a constrained system: the derivatives of the
//! tree ([`crate::derivatives`]) and of the constraint rows
//! ([`Constraint::row_tangents`](crate::constraints::Constraint::row_tangents))
//! carried through the elimination of the dependent coordinates and speeds
//! and through Kane's reduced equations.
//!
//! # The equations
//! At the operating point `(t, q₀, u₀)` the constrained accelerations `a`
//! and multipliers `λ` satisfy the tree's equations and the constraints'
//! second derivative ([`crate::constraints`]):
//!
//! ```text
//! τ(q, u, a) − τ_in = Aᵀ λ,      A a + c = 0,        A u + b = 0,    f(q) = 0
//! ```
//!
//! (`τ = M a + C − F` the inverse dynamics, `τ_in` the inputs.) Along a
//! direction `(δq, δu)` of the full state, with `∂τ/∂δq`, `∂τ/∂u`, `M` of
//! [`Model::inverse_dynamics_derivatives`](crate::Model::inverse_dynamics_derivatives)
//! evaluated **at the constrained a**, and the row tangents
//! `D = ∂(Aᵀλ)/∂δq` (fixed λ), `∂(A a + c)/∂δq`, `∂(A a + c)/∂u` (fixed a):
//!
//! ```text
//! M δa − Aᵀ δλ = (D − ∂τ/∂δq) δq − ∂τ/∂u δu + δτ_in
//! A δa = −r,    r = ∂(A a + c)/∂δq δq + ∂(A a + c)/∂u δu
//! ```
//!
//! With the split `u = (u_i, u_d)` (the linearizer's independent speeds),
//! `A_d` the dependent columns, `N = [1; −A_d⁻¹ A_i]` (so `A N = 0`) and
//! `w = (0; −A_d⁻¹ r)`, `δa = N δa_i + w` and the multipliers drop out of
//! the projection by `Nᵀ` (as in Kane's equations with dependent speeds):
//!
//! ```text
//! (Nᵀ M N) δa_i = Nᵀ ((D − ∂τ/∂δq) δq − ∂τ/∂u δu − M w + δτ_in)
//! ```
//!
//! # The directions of the state `x = (ξ_i, u_i)`
//! * The configuration constraints' chart: the dependent coordinates solve
//!   `f(q₀ ⊕ ξ) = 0`, and `∂f/∂ξ = A_h` (the holonomic rows) at ξ = 0, so a
//!   unit `ξ_i,k` moves the full tangent by `Ξ e_k`, `Ξ = [1; −A_h,d⁻¹ A_h,i]`
//!   (rows: independent, dependent coordinates).
//! * The dependent speeds follow the configuration at fixed `u_i`
//!   (`A(q) u + b(q) = 0`): `δu = U_ξ e_k`, `U_ξ = (0; −A_d⁻¹ ∂(A u + b)/∂δq Ξ)`.
//! * A unit `u_i,k` is `δq = 0`, `δu = N e_k`.
//!
//! So the columns of ξ_i are `(δq, δu) = (Ξ, U_ξ)`, those of u_i are
//! `(0, N)`, and
//!
//! ```text
//! A = [ (∂(C u)/∂ξ δq + δu)[independent coordinates] ]     B = [ 0                        ]
//!     [ δa_i                                          ]         [ (Nᵀ M N)⁻¹ Nᵀ E_in       ]
//! ```
//!
//! with `∂(C u)/∂ξ` the chart rates' term of [`super::chart`] (at the full
//! `u₀`) and `E_in` the unit forces on the input speeds. No finite
//! differences: every term is an exact derivative.

use nalgebra::DMatrix;

use crate::algorithms::derivatives::{Direction, chart_rate_block, tau_derivatives_with};
use crate::algorithms::pipeline;
use crate::constraints::{ConstraintError, ConstraintSet, ConstraintWorkspace, RowTangents};
use crate::derivatives::DynamicsDerivatives;
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::math::PIVOT_RTOL;
use crate::math::dense::{cholesky_in_place, cholesky_solve};
use crate::model::Model;
use crate::workspace::Workspace;

/// The row tangents of every constraint at the operating point (module
/// docs), column-major, one column per direction.
struct RowDerivatives {
    /// `∂(A u + b)/∂δq` (m x nu).
    velocity: DMatrix<f64>,
    /// `∂(A a + c)/∂δq` and `∂(A a + c)/∂u` (m x nu each).
    acceleration_q: DMatrix<f64>,
    acceleration_u: DMatrix<f64>,
    /// `∂(Aᵀ λ)/∂δq` (nu x nu).
    force: DMatrix<f64>,
}

/// `x = −A_d⁻¹ y` for the columns `cols` of `jac` as `A_d`, or the typed
/// error of a singular split naming the first row's constraint.
fn minus_solve(
    set: &ConstraintSet,
    jac: &DMatrix<f64>,
    rows: &[usize],
    cols: &[usize],
    y: &DMatrix<f64>,
    t: f64,
) -> Result<DMatrix<f64>, Error> {
    let ad = DMatrix::from_fn(rows.len(), cols.len(), |i, j| jac[(rows[i], cols[j])]);
    let lu = ad.lu();
    match lu.solve(y) {
        Some(x) if x.iter().all(|v| v.is_finite()) => Ok(-x),
        _ => Err(ConstraintError::SingularJacobian {
            constraint: rows.first().map_or(String::new(), |&r| set.owner(r).0),
            pivot: 0.0,
            t,
        }
        .into()),
    }
}

/// The exact `(A, B)` of [`crate::linearize::Linearizer`] at the operating
/// point `(t, q0, u0)`: [`exact_linearization`](super::exact_linearization)
/// without constraints, [`exact_constrained_linearization`] with the split
/// `speeds` named in `cws` for the call.
pub(crate) fn exact_linearization_under(
    model: &Model,
    set: &ConstraintSet,
    cws: &mut ConstraintWorkspace,
    (t, q0, u0): (f64, &[f64], &[f64]),
    coordinates: &[usize],
    speeds: &[usize],
    inputs: &[usize],
) -> Result<(DMatrix<f64>, DMatrix<f64>), Error> {
    if set.rows() == 0 {
        return Ok(crate::algorithms::derivatives::exact_linearization(
            model,
            t,
            q0,
            u0,
            coordinates,
            speeds,
            inputs,
        )?);
    }
    let dependent: Vec<usize> = (0..model.nu).filter(|r| !speeds.contains(r)).collect();
    cws.set_dependent_speeds(Some(&dependent))?;
    let result =
        exact_constrained_linearization(model, set, cws, t, q0, u0, coordinates, speeds, inputs);
    cws.set_dependent_speeds(None)?;
    result
}

/// The exact `(A, B)` of [`crate::linearize::Linearizer`] for a model under
/// a non-empty constraint set (module docs); `ws` must already hold the
/// named split `speeds` (the evaluation checks that `A_d` is regular).
#[allow(clippy::too_many_arguments)]
fn exact_constrained_linearization(
    model: &Model,
    set: &ConstraintSet,
    cws: &mut ConstraintWorkspace,
    t: f64,
    q0: &[f64],
    u0: &[f64],
    coordinates: &[usize],
    speeds: &[usize],
    inputs: &[usize],
) -> Result<(DMatrix<f64>, DMatrix<f64>), Error> {
    let (n, m) = (model.nu, set.rows());
    let eval = set.evaluate(model, cws, t, q0, u0)?;
    let udot = eval.udot().to_vec();
    let lambda = eval.multipliers().to_vec();
    let mut jac = DMatrix::zeros(m, n);
    for i in 0..m {
        for (c, &v) in eval.jacobian_row(i).unwrap_or(&[]).iter().enumerate() {
            jac[(i, c)] = v;
        }
    }
    let mut ws = Workspace::try_new(model)?;
    let mut d = DynamicsDerivatives::try_new(model)?;
    pipeline::kinematics(model, &mut ws, t, q0, u0)?;
    let rd = row_derivatives(model, set, &mut ws, &mut d, &udot, &lambda)?;

    let all_rows: Vec<usize> = (0..m).collect();
    let dep_s: Vec<usize> = (0..n).filter(|r| !speeds.contains(r)).collect();
    let (pc, ps) = (coordinates.len(), speeds.len());
    let nx = pc + ps;
    // N = [1; −A_d⁻¹ A_i].
    let ai = DMatrix::from_fn(m, ps, |i, k| jac[(i, speeds[k])]);
    let adr = minus_solve(set, &jac, &all_rows, &dep_s, &ai, t)?;
    let mut nmat = DMatrix::zeros(n, ps);
    for (k, &s) in speeds.iter().enumerate() {
        nmat[(s, k)] = 1.0;
    }
    for (row, &s) in dep_s.iter().enumerate() {
        for k in 0..ps {
            nmat[(s, k)] = adr[(row, k)];
        }
    }
    // Ξ = [1; −A_h,d⁻¹ A_h,i].
    let holonomic = &set.holonomic;
    let dep_c: Vec<usize> = (0..n).filter(|r| !coordinates.contains(r)).collect();
    let mut xi = DMatrix::zeros(n, pc);
    for (k, &c) in coordinates.iter().enumerate() {
        xi[(c, k)] = 1.0;
    }
    if !holonomic.is_empty() {
        let ahi = DMatrix::from_fn(holonomic.len(), pc, |i, k| {
            jac[(holonomic[i], coordinates[k])]
        });
        let x = minus_solve(set, &jac, holonomic, &dep_c, &ahi, t)?;
        for (row, &c) in dep_c.iter().enumerate() {
            for k in 0..pc {
                xi[(c, k)] = x[(row, k)];
            }
        }
    }
    // The directions (δq, δu) of the state's columns.
    let mut dq = DMatrix::zeros(n, nx);
    let mut du = DMatrix::zeros(n, nx);
    dq.columns_mut(0, pc).copy_from(&xi);
    let u_xi = minus_solve(set, &jac, &all_rows, &dep_s, &(&rd.velocity * &xi), t)?;
    for (row, &s) in dep_s.iter().enumerate() {
        for k in 0..pc {
            du[(s, k)] = u_xi[(row, k)];
        }
    }
    du.columns_mut(pc, ps).copy_from(&nmat);
    // δa = N δa_i + w, w_d = −A_d⁻¹ r.
    let r = &rd.acceleration_q * &dq + &rd.acceleration_u * &du;
    let w_d = minus_solve(set, &jac, &all_rows, &dep_s, &r, t)?;
    let mut w = DMatrix::zeros(n, nx);
    for (row, &s) in dep_s.iter().enumerate() {
        for k in 0..nx {
            w[(s, k)] = w_d[(row, k)];
        }
    }
    let mass = &d.mass_matrix;
    let rhs = nmat.transpose() * ((&rd.force - &d.dtau_dq) * &dq - &d.dtau_du * &du - mass * &w);
    let reduced = nmat.transpose() * mass * &nmat;
    let mut chol: Vec<f64> = (0..ps * ps)
        .map(|e| 0.5 * (reduced[(e / ps, e % ps)] + reduced[(e % ps, e / ps)]))
        .collect();
    cholesky_in_place(&mut chol, ps, PIVOT_RTOL).map_err(|(index, pivot)| {
        ConstraintError::ReducedMassNotPositiveDefinite {
            index,
            speed: model.speed_names[speeds[index]].clone(),
            pivot,
        }
    })?;
    let solve = |rhs: &DMatrix<f64>| -> DMatrix<f64> {
        let mut out = rhs.clone();
        for mut col in out.column_iter_mut() {
            let mut v: Vec<f64> = col.iter().copied().collect();
            cholesky_solve(&chol, ps, &mut v);
            col.iter_mut().zip(&v).for_each(|(c, x)| *c = *x);
        }
        out
    };
    let dai = solve(&rhs);
    let mut chart = DMatrix::zeros(n, n);
    chart_rate_block(model, u0, &mut chart);
    let top = &chart * &dq + &du;
    let mut a = DMatrix::zeros(nx, nx);
    for (i, &c) in coordinates.iter().enumerate() {
        for k in 0..nx {
            a[(i, k)] = top[(c, k)];
        }
    }
    a.rows_mut(pc, ps).copy_from(&dai);
    let mut e_in = DMatrix::zeros(n, inputs.len());
    for (k, &s) in inputs.iter().enumerate() {
        e_in[(s, k)] += 1.0;
    }
    let mut b = DMatrix::zeros(nx, inputs.len());
    b.rows_mut(pc, ps)
        .copy_from(&solve(&(nmat.transpose() * e_in)));
    let finite = a.iter().chain(b.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(ConstraintError::NonFinite {
            constraint: set.owner(0).0,
            what: "exact linearization",
            t,
        }
        .into());
    }
    Ok((a, b))
}

/// Runs the tree's tangent passes at the constrained `udot` and, after each
/// direction, asks every constraint for its row tangents.
fn row_derivatives(
    model: &Model,
    set: &ConstraintSet,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    udot: &[f64],
    lambda: &[f64],
) -> Result<RowDerivatives, Error> {
    let (n, m) = (model.nu, set.rows());
    let mut rd = RowDerivatives {
        velocity: DMatrix::zeros(m, n),
        acceleration_q: DMatrix::zeros(m, n),
        acceleration_u: DMatrix::zeros(m, n),
        force: DMatrix::zeros(n, n),
    };
    let (mut scratch_rows, mut scratch_force) = (vec![0.0; m], vec![0.0; n]);
    let t = ws.kin.t;
    tau_derivatives_with::<Error>(model, ws, d, udot, |dir, r, kin, pass| {
        let (coordinate, velocity, acceleration, force) = match dir {
            Direction::Q => (
                Some(r),
                &mut rd.velocity.as_mut_slice()[r * m..(r + 1) * m],
                &mut rd.acceleration_q.as_mut_slice()[r * m..(r + 1) * m],
                &mut rd.force.as_mut_slice()[r * n..(r + 1) * n],
            ),
            Direction::U => {
                scratch_rows.fill(0.0);
                scratch_force.fill(0.0);
                (
                    None,
                    &mut scratch_rows[..],
                    &mut rd.acceleration_u.as_mut_slice()[r * m..(r + 1) * m],
                    &mut scratch_force[..],
                )
            }
            // The hook sees the q, u and du/dt directions only.
            Direction::Udot | Direction::T => return Ok(()),
        };
        let view = Kinematics { model, buf: kin };
        for (k, con) in set.constraints.iter().enumerate() {
            let (r0, r1) = (set.row_offset[k], set.row_offset[k + 1]);
            let mut tangents = RowTangents {
                coordinate,
                r,
                s_r: kin.partial_twist[r],
                pass,
                lambda: &lambda[r0..r1],
                velocity: &mut velocity[r0..r1],
                acceleration: &mut acceleration[r0..r1],
                force: &mut force[..],
            };
            con.row_tangents(&view, &mut tangents)?;
            let bad = velocity[r0..r1]
                .iter()
                .chain(&acceleration[r0..r1])
                .chain(force.iter())
                .any(|v| !v.is_finite());
            if bad {
                return Err(ConstraintError::NonFinite {
                    constraint: con.name().to_owned(),
                    what: "row derivatives",
                    t,
                }
                .into());
            }
        }
        Ok(())
    })?;
    Ok(rd)
}
