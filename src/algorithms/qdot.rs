//! The kinematic differential equations `dq/dt = f(q, u)`, joint by joint
//! (each kind's in its file of [`crate::model::joint`]).

use crate::Model;

/// `dq/dt` without checks (lengths and finiteness verified by the caller).
pub(crate) fn kinematic_equations(model: &Model, q: &[f64], u: &[f64], qdot: &mut [f64]) {
    for j in &model.joints {
        if j.nq > 0 {
            j.kinematic_equations(q, u, qdot);
        }
    }
}
