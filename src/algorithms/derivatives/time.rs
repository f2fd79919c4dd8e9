//! The explicit time column of the derivatives: `∂τ/∂t` by the tangent
//! pass along [`Direction::T`] (the prescribed joints advancing along their
//! rates, accelerations and jerks) less the force elements' time rate, and
//! `∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t`. When a prescribed motion gives no jerk or
//! a force element does not state its time dependence, the column is
//! NaN-filled and marked unavailable, naming it (the rule is in the module
//! docs of [`crate::derivatives`]).

use super::tangent::{self, Direction, ElementTerms};
use crate::derivatives::{DynamicsDerivatives, TimeUnavailable};
use crate::math::cholesky::solve_in_place;
use crate::model::{Drive, EvalError, Model};
use crate::workspace::KinematicsBuffers;

/// Writes `d.dtau_dt` at the state of `kin` and `udot`, after
/// [`super::tau_derivatives`] has filled the base pass and the force
/// elements' data in `d`; or marks it unavailable. Errors: a non-finite
/// jerk, or a non-finite `∂τ/∂t` (an overflow), naming the joint or speed.
pub(super) fn tau_wrt_t(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsDerivatives,
    udot: &[f64],
) -> Result<(), EvalError> {
    let t = kin.t;
    let mut missing = None;
    let mut prescribed = false;
    for (k, j) in model.joints.iter().enumerate() {
        d.pass.jerk[k] = 0.0;
        if let Drive::Prescribed(motion) = &j.joint.drive {
            prescribed = true;
            match motion.jerk(t) {
                Some(x) if x.is_finite() => d.pass.jerk[k] = x,
                Some(_) => {
                    return Err(EvalError::NonFiniteInput {
                        source_name: format!(
                            "jerk of the prescribed motion of joint `{}`",
                            j.joint.name
                        ),
                        t,
                    });
                }
                None => {
                    missing.get_or_insert(TimeUnavailable::Motion { body: k });
                }
            }
        }
    }
    d.time_unavailable = missing.or(d.element_time_unknown.map(TimeUnavailable::Element));
    if d.time_unavailable.is_some() {
        d.dtau_dt.fill(f64::NAN);
        return Ok(());
    }
    if model.nu == 0 {
        return Ok(());
    }
    if prescribed {
        let terms = ElementTerms {
            field: d.uniform_field,
            stiffness: &d.stiffness,
            damping: &d.damping,
        };
        tangent::directional(
            model,
            kin,
            udot,
            &terms,
            &mut d.pass,
            Direction::T,
            0,
            &mut d.dtau_dt,
        );
    } else {
        // Without prescribed joints the pass along t has a zero direction
        // (no coordinate, speed or acceleration moves with t): its result
        // is zero, exactly (up to the sign of a zero: the pass could give
        // −0), and only the elements' own rate remains.
        d.dtau_dt.fill(0.0);
    }
    // τ = ID − F: the elements' own rate enters with a minus sign.
    for (x, f) in d.dtau_dt.iter_mut().zip(&d.force_time_rate) {
        *x -= f;
    }
    match d.dtau_dt.iter().position(|x| !x.is_finite()) {
        Some(r) => Err({
            not_formed(d);
            EvalError::NonFiniteInput {
                source_name: format!(
                    "the time derivative of the inverse dynamics (an overflow of the state or du/dt) on speed `{}`",
                    model.speed_names[r]
                ),
                t,
            }
        }),
        None => Ok(()),
    }
}

/// Marks the time column not formed (NaN), as each derivative call starts
/// and as a failed one ends: no column of an earlier call is ever read.
pub(super) fn not_formed(d: &mut DynamicsDerivatives) {
    d.time_unavailable = Some(TimeUnavailable::NotFormed);
    d.udot_time_formed = false;
    d.dtau_dt.fill(f64::NAN);
    d.dudot_dt.fill(f64::NAN);
}

/// `d.dudot_dt = −M⁻¹ d.dtau_dt`, by the Cholesky factor in `d.factor` on
/// the reference path and by `M⁻¹` (formed by then) otherwise: a product
/// of independent entries, where the solves chain their divisions (NaN
/// when the time column is unavailable).
pub(super) fn udot_wrt_t(d: &mut DynamicsDerivatives) {
    if d.time_unavailable.is_some() {
        d.dudot_dt.fill(f64::NAN);
        return;
    }
    if d.reference {
        for (x, tau) in d.dudot_dt.iter_mut().zip(&d.dtau_dt) {
            *x = -tau;
        }
        solve_in_place(&d.factor, &mut d.dudot_dt);
    } else {
        // −Σ_k (M⁻¹)_·k τ_t,k, column by column (M⁻¹ is column-major).
        let n = d.dtau_dt.len();
        d.dudot_dt.fill(0.0);
        for (column, &tau) in d
            .inverse_mass_matrix
            .as_slice()
            .chunks_exact(n.max(1))
            .zip(&d.dtau_dt)
        {
            for (x, &minv) in d.dudot_dt.iter_mut().zip(column) {
                *x -= minv * tau;
            }
        }
    }
    d.udot_time_formed = true;
}
