//! The evaluation pipeline: each stage a function of (model, workspace),
//! reading the outputs of the stages before it from the workspace and
//! writing its own group. The `impl Model` facade
//! ([`crate::model::evaluate`]) and the constrained equations
//! ([`crate::constraints`]) are sequences of these calls:
//!
//! | stage | needs | writes |
//! |---|---|---|
//! | [`kinematics`] | (t, q, u) | `ws.kin`: poses, twists, partial twists, bias accelerations |
//! | [`equations`] | kinematics | `ws.dynamics`: applied forces, composite inertias, `F`, `C`, the upper triangle of `M` |
//! | [`mass_matrix`] | kinematics | `ws.dynamics`: composite inertias, the upper triangle of `M` |
//! | [`symmetrize`] | `M`'s upper triangle | its lower triangle |
//! | [`solve`] | equations | `ws.dynamics.udot`: `M du/dt = F − C` by Cholesky |
//! | [`articulated_body`] | kinematics | applied forces, `ws.articulated`, du/dt in O(n) |
//! | [`accelerations`] | a solved du/dt in `ws.dynamics.udot` | body accelerations |
//! | [`drive_forces`] | accelerations | the subtree wrenches of the drive forces |
//! | [`inverse_dynamics`] | kinematics, a given du/dt | applied forces, `ws.inverse`: τ and the drive forces in O(n) |
//! | [`generalized_gravity`] | (t, q) | the kinematics at rest, the gravity elements' forces, `ws.inverse` |
//!
//! The constrained equations run kinematics and equations only: they solve
//! `Nᵀ M N` themselves, so the tree's own `M` need not be invertible.

use super::{
    aba, accelerations as acc, applied_forces, drive_forces as drives, kane, kinematics as kin,
    rnea,
};
use crate::model::EvalError;
use crate::model::Model;
use crate::workspace::Workspace;

/// The kinematics stage at `(t, q, u)`, after checking that `ws` belongs to
/// `model` (errors of [`Model::kinematics`]).
pub(crate) fn kinematics(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    ws.check(model)?;
    kin::forward_pass(model, &mut ws.kin, t, q, u)
}

/// Applied forces and the terms of `M du/dt = F − C` (no solve), allocating
/// the dense group on first use. Needs [`kinematics`].
pub(crate) fn equations(model: &Model, ws: &mut Workspace) -> Result<(), EvalError> {
    ws.ensure_dense(model)?;
    ws.dynamics.free_fall = false;
    kane::equations_pass(model, &ws.kin, &mut ws.dynamics)
}

/// As [`equations`], with the applied forces in the free-falling frame
/// where a force element offers one (body 0 on a free joint): `F` then
/// holds the generalized forces less those of the frame's uniform field,
/// and [`solve`] adds the frame's acceleration back. For the tree's own
/// solve only; [`restore_frame`] puts the whole forces back for reports.
pub(crate) fn equations_in_free_fall(model: &Model, ws: &mut Workspace) -> Result<(), EvalError> {
    ws.ensure_dense(model)?;
    ws.dynamics.free_fall = true;
    kane::equations_pass(model, &ws.kin, &mut ws.dynamics)
}

/// Adds the free-falling frame's uniform field back into `F` and the
/// subtree sums of the applied wrenches, so that the view reports the
/// whole forces. Needs [`equations_in_free_fall`].
pub(crate) fn restore_frame(model: &Model, ws: &mut Workspace) {
    kane::restore_frame(model, &ws.kin, &mut ws.dynamics);
}

/// The mass matrix's upper triangle alone. Needs [`kinematics`].
pub(crate) fn mass_matrix(model: &Model, ws: &mut Workspace) -> Result<(), EvalError> {
    ws.ensure_dense(model)?;
    kane::mass_matrix_pass(model, &ws.kin, &mut ws.dynamics);
    Ok(())
}

/// Copies the mass matrix's upper triangle into its lower one.
pub(crate) fn symmetrize(ws: &mut Workspace) {
    kane::symmetrize(&mut ws.dynamics.mass_matrix);
}

/// `M du/dt = F − C` by Cholesky into `ws.dynamics.udot`. Needs [`equations`].
pub(crate) fn solve(model: &Model, ws: &mut Workspace) -> Result<(), EvalError> {
    kane::solve(model, &mut ws.dynamics)
}

/// Applied forces and the articulated-body recursion, du/dt into `udot`.
/// Needs [`kinematics`].
pub(crate) fn articulated_body(
    model: &Model,
    ws: &mut Workspace,
    udot: &mut [f64],
) -> Result<(), EvalError> {
    ws.dynamics.free_fall = true;
    applied_forces::accumulate(model, &ws.kin, &mut ws.dynamics)?;
    let d = &ws.dynamics;
    aba::articulated_body_pass(
        model,
        &ws.kin,
        &d.external,
        &d.joint_forces,
        &mut ws.articulated,
        udot,
    )?;
    kane::add_frame_acceleration(model, &ws.dynamics.frame_acceleration, udot);
    Ok(())
}

/// Body accelerations at the du/dt in `ws.dynamics.udot`.
pub(crate) fn accelerations(model: &Model, ws: &mut Workspace) {
    acc::body_accelerations(model, &ws.kin, &mut ws.dynamics);
}

/// The subtree wrenches the drive forces are read from. Needs
/// [`accelerations`].
pub(crate) fn drive_forces(model: &Model, ws: &mut Workspace) {
    drives::subtree_wrenches(model, &ws.kin, &mut ws.dynamics);
}

/// Applied forces and the recursive Newton-Euler pass at the given `udot`
/// (length nu, checked by the caller). Needs [`kinematics`].
pub(crate) fn inverse_dynamics(
    model: &Model,
    ws: &mut Workspace,
    udot: &[f64],
) -> Result<(), EvalError> {
    // Whole forces: the recursion has no free-falling frame to move a
    // uniform field into. Uniform gravity is folded into the ground's
    // acceleration instead (`rnea::inverse_dynamics_folded`).
    ws.dynamics.free_fall = false;
    let (any, g) = applied_forces::accumulate_folded(model, &ws.kin, &mut ws.dynamics, false)?;
    rnea::inverse_dynamics_folded(model, &ws.kin, &ws.dynamics, any, &g, udot, &mut ws.inverse);
    rnea::check_result(model, &ws.inverse, ws.kin.t)
}

/// The kinematics at rest at `(t, q)`, the gravity elements' forces and the
/// recursive Newton-Euler pass at du/dt = 0 (errors of
/// [`Model::kinematics`]).
pub(crate) fn generalized_gravity(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
) -> Result<(), EvalError> {
    ws.check(model)?;
    // The zero buffer serves as u and du/dt; taking it out of the group
    // (no allocation) lets the pass borrow the rest mutably.
    ws.dynamics.free_fall = false;
    let zeros = std::mem::take(&mut ws.inverse.zeros);
    let result = kin::forward_pass_at_rest(model, &mut ws.kin, t, q, &zeros)
        .and_then(|()| applied_forces::accumulate_folded(model, &ws.kin, &mut ws.dynamics, true));
    if let Ok((any, g)) = result {
        let d = &ws.dynamics;
        rnea::inverse_dynamics_folded(model, &ws.kin, d, any, &g, &zeros, &mut ws.inverse);
    }
    ws.inverse.zeros = zeros;
    result?;
    rnea::check_result(model, &ws.inverse, ws.kin.t)
}

/// Finite states can still overflow (speeds of 1e154 square to infinity in
/// the velocity products): a non-finite du/dt is refused with
/// [`EvalError::Overflow`], naming the first such speed, rather than
/// returned with `Ok`.
pub(crate) fn check_overflow(model: &Model, udot: &[f64], t: f64) -> Result<(), EvalError> {
    match udot.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(EvalError::Overflow {
            what: "du/dt",
            index,
            speed: model.speed_names[index].clone(),
            t,
        }),
    }
}
