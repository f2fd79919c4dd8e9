//! Inverse dynamics of the prescribed joints: the generalized force each
//! drive exerts to hold its coordinate on the prescribed motion.

use crate::Model;
use crate::spatial::{Force, Inertia};
use crate::workspace::{DynamicsBuffers, KinematicsBuffers};

/// The drive force of body `k`'s prescribed joint (see
/// [`Dynamics::drive_forces`](crate::Dynamics::drive_forces)). Needs the
/// kinematics, the dynamics pass (subtree sums of the external wrenches) and
/// the body accelerations.
pub(crate) fn drive_force(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &DynamicsBuffers,
    k: usize,
) -> f64 {
    let mut total = Force::ZERO - d.external[k]; // subtree sum
    for b in (k..model.bodies.len()).filter(|&b| model.supports(k, b)) {
        let inertia =
            Inertia::from_body(model.bodies[b].mass(), &kin.com[b], &kin.inertia_world[b]);
        let tw = &kin.twist[b];
        total += inertia.mul(&d.acceleration[b]) + tw.cross_force(&inertia.mul(tw));
    }
    // Joint force elements on the coordinate share the load with the drive.
    kin.joint_axis[k].dot(&total) - d.prescribed_joint_forces[k]
}
