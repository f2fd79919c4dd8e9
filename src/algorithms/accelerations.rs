//! Body accelerations at the solved du/dt: one sweep from the root outwards.

use crate::Model;
use crate::spatial::Motion;
use crate::workspace::{DynamicsBuffers, KinematicsBuffers};

/// Spatial accelerations of the bodies at the solved du/dt.
pub(crate) fn body_accelerations(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    for (k, j) in model.joints.iter().enumerate() {
        let (a_par, a0_par) = match model.topology.parent[k] {
            Some(p) => (d.acceleration[p], kin.frame_bias_acceleration[p]),
            None => (Motion::ZERO, Motion::ZERO),
        };
        // a_k = a_parent + (a0_k − a0_parent) + Σ_r S_r du_r/dt
        let mut a = a_par + kin.frame_bias_acceleration[k];
        a.ang -= a0_par.ang;
        a.lin -= a0_par.lin;
        for r in j.u_offset..j.u_offset + j.nu {
            a += kin.partial_twist[r].scaled(d.udot[r]);
        }
        d.acceleration[k] = a;
    }
}
