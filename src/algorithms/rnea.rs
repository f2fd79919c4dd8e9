//! Inverse dynamics by the recursive Newton-Euler algorithm: the generalized
//! forces that produce a given du/dt, in O(n) for a tree of n bodies
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §5.3; the same
//! recursion as Pinocchio's `rnea`).
//!
//! Every vector is in world components about the computation origin O'
//! ([`crate::math::spatial`]), as in the kinematics pass, so no coordinate
//! transform runs between bodies. With `S` a joint's motion subspace (its
//! speeds' partial twists), `c_k = a0_k − a0_parent` its velocity-product
//! acceleration (which carries a prescribed joint's known acceleration),
//! `I_k` the body's spatial inertia, `v_k` its twist, `f_k^ext` the applied
//! wrench of the force elements and `τ^el` their generalized joint forces:
//!
//! ```text
//! forward:   a_k = a_parent + c_k + S_k du_k/dt
//!            f_k = I_k a_k + v_k ×* I_k v_k − f_k^ext
//! backward:  f_parent += f_k               (children before parents)
//!            τ_r = S_r · f_k − τ^el_r      (each speed r of joint k)
//!            τ_k^drive = S_k · f_k − τ^el_k (each prescribed joint k)
//! ```
//!
//! After the backward sweep `f_k` is the wrench the joint of body k
//! transmits to its subtree. The pass writes τ, the drive forces and the
//! body accelerations; it never forms the mass matrix.

use crate::Model;
use crate::math::spatial::Inertia;
use crate::model::EvalError;
use crate::workspace::{DynamicsBuffers, InverseBuffers, KinematicsBuffers};

/// Runs both sweeps on the kinematics in `kin`, with the applied forces of
/// `applied` (per-body wrenches about O', per-speed and per-prescribed-joint
/// joint forces, as `applied_forces::accumulate` leaves them) and the
/// generalized accelerations `udot` (length nu), writing τ into
/// `id.tau` and the drive forces into `id.drive`.
pub(crate) fn inverse_dynamics_pass(
    model: &Model,
    kin: &KinematicsBuffers,
    applied: &DynamicsBuffers,
    udot: &[f64],
    id: &mut InverseBuffers,
) {
    let (nb, nu) = (model.bodies.len(), model.nu);
    // Equal lengths up front let the compiler drop most bounds checks below.
    let joints = &model.joints[..nb];
    let s_all = &kin.partial_twist[..nu];
    let udot = &udot[..nu];
    let (bodies, com, inertia_world, twist, a0) = (
        &model.bodies[..nb],
        &kin.com[..nb],
        &kin.inertia_world[..nb],
        &kin.frame_twist[..nb],
        &kin.frame_bias_acceleration[..nb],
    );
    let external = &applied.external[..nb];
    let (accel, wrench) = (&mut id.acceleration[..nb], &mut id.wrench[..nb]);
    for k in 0..nb {
        let j = &joints[k];
        // a_k = a_parent + (a0_k − a0_parent) + S_k du_k/dt.
        let mut a = a0[k];
        if let Some(p) = j.parent {
            let (ap, a0p) = (&accel[p], &a0[p]);
            a.ang += ap.ang - a0p.ang;
            a.lin += ap.lin - a0p.lin;
        }
        for r in j.u_offset..j.u_offset + j.nu {
            a += s_all[r].scaled(udot[r]);
        }
        accel[k] = a;
        let inertia = Inertia::from_body(bodies[k].mass(), &com[k], &inertia_world[k]);
        wrench[k] = inertia.mul(&a) + inertia.bias_force(&twist[k]) - external[k];
    }
    let joint_forces = &applied.joint_forces[..nu];
    let tau = &mut id.tau[..nu];
    for k in (0..nb).rev() {
        let j = &joints[k];
        let f = wrench[k];
        for r in j.u_offset..j.u_offset + j.nu {
            tau[r] = s_all[r].dot(&f) - joint_forces[r];
        }
        if let Some(p) = j.parent {
            wrench[p] += f;
        }
    }
    for (slot, &k) in id.drive.iter_mut().zip(&model.topology.prescribed) {
        *slot = kin.joint_axis[k].dot(&wrench[k]) - applied.prescribed_joint_forces[k];
    }
}

/// Finite inputs can still overflow (speeds of 1e154 square to infinity):
/// a non-finite τ or drive force is refused, naming the speed or joint,
/// rather than returned.
pub(crate) fn check_result(model: &Model, id: &InverseBuffers, t: f64) -> Result<(), EvalError> {
    if let Some(r) = id.tau.iter().position(|x| !x.is_finite()) {
        return Err(EvalError::NonFiniteInput {
            source_name: format!(
                "the inverse dynamics (an overflow of the state or du/dt) on speed `{}`",
                model.speed_names[r]
            ),
            t,
        });
    }
    if let Some(i) = id.drive.iter().position(|x| !x.is_finite()) {
        let k = model.topology.prescribed[i];
        return Err(EvalError::NonFiniteInput {
            source_name: format!(
                "the inverse dynamics (an overflow of the state or du/dt) on the drive of joint `{}`",
                model.joints[k].joint.name
            ),
            t,
        });
    }
    Ok(())
}
