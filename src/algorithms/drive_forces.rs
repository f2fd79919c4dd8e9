//! Inverse dynamics of the prescribed joints: the generalized force each
//! drive exerts to hold its coordinate on the prescribed motion,
//! `τ_k = S_k · Σ_{b in subtree(k)} (I_b a_b + v_b ×* I_b v_b − F_b) − τ_elements`.
//!
//! One backward sweep forms the subtree sums for every body at once, so all
//! the drive forces cost O(n) together, however many joints are prescribed.

use crate::Model;
use crate::spatial::Inertia;
use crate::workspace::{DynamicsBuffers, KinematicsBuffers};

/// Fills `d.drive_wrench` with each subtree's inertial wrench
/// `Σ (I a + v ×* I v)`. Needs the body accelerations. Skipped (the buffer is
/// left as it is) when no joint is prescribed. The view
/// [`Dynamics`](crate::Dynamics) reads each drive force from these sums in O(1).
pub(crate) fn subtree_wrenches(model: &Model, kin: &KinematicsBuffers, d: &mut DynamicsBuffers) {
    if model.topology.prescribed.is_empty() {
        return;
    }
    for k in 0..model.bodies.len() {
        let inertia =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
        let tw = &kin.frame_twist[k];
        d.drive_wrench[k] = inertia.mul(&d.acceleration[k]) + inertia.bias_force(tw);
    }
    // Children have larger indices than their parents: a reverse sweep adds
    // every subtree into its parent after the subtree is complete.
    for k in (0..model.bodies.len()).rev() {
        if let Some(p) = model.topology.parent[k] {
            let w = d.drive_wrench[k];
            d.drive_wrench[p] += w;
        }
    }
}
