//! Exact derivatives of the inverse and forward dynamics, as stages of
//! (model, workspace, derivatives buffers): the force elements' derivative
//! data, the all-columns sweep ([`sweep`]) or, as the reference and for the
//! constrained linearization's per-direction hook, the tangent-linear pass
//! over every direction ([`tangent`]), and the solves with the mass matrix; [`chart`] carries them to the raw
//! coordinates (the ODE layer's state Jacobian) and to the linearization's
//! chart. The equations are in the module docs of [`crate::derivatives`].

mod chart;
mod pairs;
mod sweep;
mod tangent;
mod time;

pub(crate) use chart::{chart_rate_block, exact_linearization, state_jacobian};
pub(crate) use tangent::fixed_in_child;

pub(crate) use tangent::Direction;
use tangent::ElementTerms;

use super::{applied_forces, pipeline};
use crate::derivatives::DynamicsDerivatives;
use crate::kinematics::Kinematics;
use crate::math::cholesky::{cholesky_in_place_with, solve_in_place};
use crate::math::spd_inverse::inverse_from_factor;
use crate::math::symmetric_product::neg_mul_symmetric;
use crate::model::force_derivatives::ForceDerivatives;
use crate::model::view::all_finite;
use crate::model::{EvalError, Model};
use crate::workspace::Workspace;

/// The kinematics stage must have run at the state. Fills the applied
/// forces (whole, no free-falling frame) and the force elements'
/// derivative data, runs the base pass at `udot` and every column:
/// `d.tau`, `d.dtau_dq`, `d.dtau_du`, `d.mass_matrix`, by the all-columns
/// sweep ([`sweep`]), or by one tangent pass per column where `d` asks for
/// the reference ([`DynamicsDerivatives::use_tangent_reference`]).
fn tau_derivatives(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    udot: &[f64],
) -> Result<(), EvalError> {
    if d.reference {
        return tau_derivatives_with(model, ws, d, udot, |_, _, _, _| Ok(()));
    }
    base(model, ws, d, udot)?;
    let terms = ElementTerms {
        field: d.uniform_field,
        stiffness: &d.stiffness,
        damping: &d.damping,
    };
    sweep::all_columns(
        model,
        &ws.kin,
        udot,
        &terms,
        &d.pass,
        &mut d.sweep,
        &mut d.dtau_dq,
        &mut d.dtau_du,
        &mut d.mass_matrix,
    );
    check_finite(model, d, ws.kin.t)
}

/// The applied forces, the force elements' derivative data and the base
/// pass at `udot` (τ and what the columns need).
fn base(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    udot: &[f64],
) -> Result<(), EvalError> {
    ws.dynamics.free_fall = false;
    applied_forces::accumulate(model, &ws.kin, &mut ws.dynamics)?;
    element_terms(model, ws, d)?;
    tangent::base_pass(
        model,
        &ws.kin,
        &ws.dynamics.external,
        &ws.dynamics.joint_forces,
        udot,
        &mut d.pass,
        &mut d.tau,
    );
    Ok(())
}

/// As [`tau_derivatives`] by the tangent pass, calling `hook(dir, r, kin,
/// pass)` after each direction's tangent pass, while its body tangents are
/// in `pass`.
pub(crate) fn tau_derivatives_with<E: From<EvalError>>(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    udot: &[f64],
    mut hook: impl FnMut(
        Direction,
        usize,
        &crate::workspace::KinematicsBuffers,
        &crate::derivatives::TangentBuffers,
    ) -> Result<(), E>,
) -> Result<(), E> {
    base(model, ws, d, udot)?;
    let kin = &ws.kin;
    let nu = model.nu;
    let terms = ElementTerms {
        field: d.uniform_field,
        stiffness: &d.stiffness,
        damping: &d.damping,
    };
    for (dir, out) in [
        (Direction::Q, &mut d.dtau_dq),
        (Direction::U, &mut d.dtau_du),
        (Direction::Udot, &mut d.mass_matrix),
    ] {
        let out = out.as_mut_slice();
        for r in 0..nu {
            let column = &mut out[r * nu..(r + 1) * nu];
            tangent::directional(model, kin, udot, &terms, &mut d.pass, dir, r, column);
            hook(dir, r, kin, &d.pass)?;
        }
    }
    Ok(check_finite(model, d, kin.t)?)
}

/// Asks every force element for its derivative data (the default refuses).
fn element_terms(
    model: &Model,
    ws: &Workspace,
    d: &mut DynamicsDerivatives,
) -> Result<(), EvalError> {
    d.uniform_field = nalgebra::Vector3::zeros();
    // Through the slices: one memset each (nalgebra's `fill` walks the
    // matrix by index).
    d.stiffness.as_mut_slice().fill(0.0);
    d.damping.as_mut_slice().fill(0.0);
    d.force_time_rate.fill(0.0);
    d.element_time_unknown = None;
    let view = Kinematics {
        model,
        buf: &ws.kin,
    };
    let mut acc = ForceDerivatives {
        kin: Kinematics {
            model,
            buf: &ws.kin,
        },
        uniform_field: &mut d.uniform_field,
        stiffness: &mut d.stiffness,
        damping: &mut d.damping,
        time_rate: &mut d.force_time_rate,
        time_unknown: &mut d.element_time_unknown,
    };
    for element in &model.forces {
        element.add_derivatives(&view, &mut acc)?;
        element.add_time_derivative(&view, &mut acc)?;
    }
    let finite = all_finite(d.uniform_field.as_slice())
        && all_finite(d.stiffness.as_slice())
        && all_finite(d.damping.as_slice())
        && all_finite(&d.force_time_rate);
    if !finite {
        return Err(EvalError::NonFiniteInput {
            source_name: "the force elements' derivatives".to_owned(),
            t: ws.kin.t,
        });
    }
    Ok(())
}

/// Finite inputs can still overflow: a non-finite τ or derivative is
/// refused, naming the speed, rather than returned.
fn check_finite(model: &Model, d: &DynamicsDerivatives, t: f64) -> Result<(), EvalError> {
    let nu = model.nu;
    let all = [
        d.tau.as_slice(),
        d.dtau_dq.as_slice(),
        d.dtau_du.as_slice(),
        d.mass_matrix.as_slice(),
    ];
    // One branch-free pass first, the search only on failure.
    if all.iter().all(|m| all_finite(m)) {
        return Ok(());
    }
    let bad = |m: &[f64]| m.iter().position(|x| !x.is_finite()).map(|i| i % nu);
    let row = bad(all[0])
        .or_else(|| bad(all[1]))
        .or_else(|| bad(all[2]))
        .or_else(|| bad(all[3]));
    match row {
        Some(r) => Err(EvalError::NonFiniteInput {
            source_name: format!(
                "the inverse dynamics derivatives (an overflow of the state or du/dt) on speed `{}`",
                model.speed_names[r]
            ),
            t,
        }),
        None => Ok(()),
    }
}

/// The derivatives of τ at `(t, q, u, udot)` (lengths and finiteness of
/// `udot` checked by the caller); the du/dt results are set to NaN.
pub(crate) fn inverse_dynamics_derivatives(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    t: f64,
    q: &[f64],
    u: &[f64],
    udot: &[f64],
) -> Result<(), EvalError> {
    d.check(model)?;
    time::not_formed(d);
    pipeline::kinematics(model, ws, t, q, u)?;
    for m in [&mut d.dudot_dq, &mut d.dudot_du, &mut d.inverse_mass_matrix] {
        m.fill(f64::NAN);
    }
    d.udot.iter_mut().for_each(|x| *x = f64::NAN);
    tau_derivatives(model, ws, d, udot)?;
    time::tau_wrt_t(model, &ws.kin, d, udot)
}

/// The forward dynamics at `(t, q, u)` and its derivatives: du/dt, the
/// derivatives of τ there, and `−M⁻¹ ∂τ/∂x`, `M⁻¹` from the Cholesky
/// factor of M (the reference: two triangular solves per column).
pub(crate) fn udot_derivatives(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    udot_derivatives_with(model, ws, d, t, q, u, true)
}

/// [`udot_derivatives`], with the time column only if `with_time` (the
/// exact state Jacobian and linearization hold t fixed: they skip it, so
/// neither its cost nor its failures, a jerk's or an overflow of `∂τ/∂t`,
/// reach them). A failed call leaves the time column marked not formed.
pub(crate) fn udot_derivatives_with(
    model: &Model,
    ws: &mut Workspace,
    d: &mut DynamicsDerivatives,
    t: f64,
    q: &[f64],
    u: &[f64],
    with_time: bool,
) -> Result<(), EvalError> {
    d.check(model)?;
    time::not_formed(d);
    let mut udot = std::mem::take(&mut d.udot);
    let result = model
        .udot(ws, t, q, u, &mut udot)
        .and_then(|()| tau_derivatives(model, ws, d, &udot))
        .and_then(|()| {
            if with_time {
                time::tau_wrt_t(model, &ws.kin, d, &udot)
            } else {
                Ok(())
            }
        });
    d.udot = udot;
    if let Err(e) = result {
        time::not_formed(d);
        return Err(e);
    }
    // `d.inverse_factor` is scratch until the inverse below fills it.
    let factored = cholesky_in_place_with(&d.mass_matrix, &mut d.factor, &mut d.inverse_factor);
    if factored.is_err() {
        time::not_formed(d);
    }
    factored.map_err(|(index, pivot)| EvalError::not_positive_definite(model, index, pivot))?;
    if d.reference {
        // The reference: one pair of triangular solves per column.
        reference_solves(model.nu, d);
    } else {
        // M⁻¹ from the factor, then the two products by matrix multiplication.
        inverse_from_factor(&d.factor, &mut d.inverse_factor, &mut d.inverse_mass_matrix);
        neg_mul_symmetric(&d.inverse_mass_matrix, &d.dtau_dq, &mut d.dudot_dq);
        neg_mul_symmetric(&d.inverse_mass_matrix, &d.dtau_du, &mut d.dudot_du);
    }
    if with_time {
        time::udot_wrt_t(d);
    }
    Ok(())
}

/// `−M⁻¹ ∂τ/∂δq`, `−M⁻¹ ∂τ/∂u` and `M⁻¹` by two triangular solves per
/// column with the Cholesky factor in `d.factor`.
fn reference_solves(nu: usize, d: &mut DynamicsDerivatives) {
    let (dq, du, minv) = (
        d.dudot_dq.as_mut_slice(),
        d.dudot_du.as_mut_slice(),
        d.inverse_mass_matrix.as_mut_slice(),
    );
    dq.copy_from_slice(d.dtau_dq.as_slice());
    du.copy_from_slice(d.dtau_du.as_slice());
    minv.fill(0.0);
    for r in 0..nu {
        let col = r * nu..(r + 1) * nu;
        for x in dq[col.clone()].iter_mut().chain(du[col.clone()].iter_mut()) {
            *x = -*x;
        }
        solve_in_place(&d.factor, &mut dq[col.clone()]);
        solve_in_place(&d.factor, &mut du[col.clone()]);
        minv[r * nu + r] = 1.0;
        solve_in_place(&d.factor, &mut minv[col]);
    }
}
