//! The kinematic differential equations `dq/dt = f(q, u)`.

use crate::Model;
use crate::model::JointKind;

/// `dq/dt` without checks (lengths and finiteness verified by the caller).
pub(crate) fn kinematic_equations(model: &Model, q: &[f64], u: &[f64], qdot: &mut [f64]) {
    for j in &model.joints {
        if j.nq == 0 {
            continue;
        }
        let (qo, uo) = (j.q_offset, j.u_offset);
        let quat_at = match j.joint.kind {
            JointKind::Free => {
                qdot[qo..qo + 3].copy_from_slice(&u[uo..uo + 3]);
                Some((qo + 3, uo + 3))
            }
            JointKind::Spherical => Some((qo, uo)),
            _ => {
                qdot[qo] = u[uo];
                None
            }
        };
        if let Some((qi, ui)) = quat_at {
            // The normalized quaternion: the rates then do not change when a
            // projection rescales q, so a cached derivative stays exact.
            let n = (q[qi] * q[qi]
                + q[qi + 1] * q[qi + 1]
                + q[qi + 2] * q[qi + 2]
                + q[qi + 3] * q[qi + 3])
                .sqrt();
            let (w, x, y, z) = (q[qi] / n, q[qi + 1] / n, q[qi + 2] / n, q[qi + 3] / n);
            let (p, r, s) = (u[ui], u[ui + 1], u[ui + 2]);
            // ½ q ⊗ (0, ω), written out.
            qdot[qi] = 0.5 * (-x * p - y * r - z * s);
            qdot[qi + 1] = 0.5 * (w * p + y * s - z * r);
            qdot[qi + 2] = 0.5 * (w * r + z * p - x * s);
            qdot[qi + 3] = 0.5 * (w * s + x * r - y * p);
        }
    }
}
