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
//! forward:   a_k = a_parent + c_k + S_k du_k/dt,   a_parent of a root = (0, −g)
//!            f_k = I_k a_k + v_k ×* I_k v_k − f_k^ext
//! backward:  f_parent += f_k               (children before parents)
//!            τ_r = S_r · f_k − τ^el_r      (each speed r of joint k)
//!            τ_k^drive = S_k · f_k − τ^el_k (each prescribed joint k)
//! ```
//!
//! After the backward sweep `f_k` is the wrench the joint of body k
//! transmits to its subtree. The pass writes τ, the drive forces and the
//! body accelerations; it never forms the mass matrix.
//!
//! Uniform gravity `g` (the model's [`UniformGravity`](crate::UniformGravity)
//! elements, summed) is not among `f^ext`: as in Pinocchio's `rnea`, the
//! ground accelerates at `−g` instead, which gives every body the extra
//! inertial wrench `I_k (0, −g) = −(c_k × m_k g, m_k g)`, the negated
//! gravity wrench, at no cost per body. The results equal those of the
//! per-body forces to round-off. Other fields (central gravity, a user's
//! own) stay force elements. `I_k a_k + v_k ×* I_k v_k` is evaluated at
//! the mass centre ([`newton_euler`]), without forming `I_k` about O'.

use nalgebra::{Matrix3, Vector3};

use crate::Model;
use crate::math::spatial::{Force, Motion, mat_vec};
use crate::model::EvalError;
use crate::workspace::{DynamicsBuffers, InverseBuffers, KinematicsBuffers};

/// Runs both sweeps on the kinematics in `kin`, with the applied forces of
/// `applied` (per-body wrenches about O', per-speed and per-prescribed-joint
/// joint forces, as `applied_forces::accumulate_folded` leaves them; read
/// only if `with_applied`) and the generalized accelerations `udot`
/// (length nu), writing τ into `id.tau` and the drive forces into
/// `id.drive`. The uniform gravity `g` is folded into
/// the ground's spatial acceleration: every root body's recursion starts
/// from `a_ground = (0, −g)` (Featherstone §5.3; Pinocchio's `a_0 = −g`)
/// instead of `applied` holding `m_k g` at each mass centre. The two agree
/// to round-off: `I_k (0, −g) = −(c_k × m_k g, m_k g)`, the negated
/// gravity wrench.
pub(crate) fn inverse_dynamics_folded(
    model: &Model,
    kin: &KinematicsBuffers,
    applied: &DynamicsBuffers,
    with_applied: bool,
    gravity: &Vector3<f64>,
    udot: &[f64],
    id: &mut InverseBuffers,
) {
    if with_applied {
        pass::<true>(model, kin, applied, gravity, udot, id);
    } else {
        pass::<false>(model, kin, applied, gravity, udot, id);
    }
}

/// The sweeps; `APPLIED` (a constant, so the loops carry no test) says
/// whether the force elements' buffers are read.
#[inline(always)]
fn pass<const APPLIED: bool>(
    model: &Model,
    kin: &KinematicsBuffers,
    applied: &DynamicsBuffers,
    gravity: &Vector3<f64>,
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
    let ground = Motion {
        ang: Vector3::zeros(),
        lin: -gravity,
    };
    // `delta[k] = a_k − a0_k`: the part of the acceleration that du/dt
    // (and the ground's) gives, summed down the tree; a0_k already holds
    // the velocity products of the whole path.
    let (delta, wrench) = (&mut id.acceleration[..nb], &mut id.wrench[..nb]);
    for k in 0..nb {
        let j = &joints[k];
        let mut d = match j.parent {
            Some(p) => delta[p],
            None => ground,
        };
        for r in j.u_offset..j.u_offset + j.nu {
            d += s_all[r].scaled(udot[r]);
        }
        delta[k] = d;
        let a = a0[k] + d;
        let f = newton_euler(bodies[k].mass(), &com[k], &inertia_world[k], &twist[k], &a);
        wrench[k] = if APPLIED { f - external[k] } else { f };
    }
    let joint_forces = &applied.joint_forces[..nu];
    let tau = &mut id.tau[..nu];
    for k in (0..nb).rev() {
        let j = &joints[k];
        let f = wrench[k];
        for r in j.u_offset..j.u_offset + j.nu {
            tau[r] = s_all[r].dot(&f);
            if APPLIED {
                tau[r] -= joint_forces[r];
            }
        }
        if let Some(p) = j.parent {
            wrench[p] += f;
        }
    }
    for (slot, &k) in id.drive.iter_mut().zip(&model.topology.prescribed) {
        *slot = kin.joint_axis[k].dot(&wrench[k]);
        if APPLIED {
            *slot -= applied.prescribed_joint_forces[k];
        }
    }
}

/// The body's inertial wrench `I a + v ×* I v` about O' from its mass `m`,
/// mass centre `c` (relative to O') and central inertia `i_c` (world
/// components), twist `v = (ω, v_O')` and spatial acceleration
/// `a = (α, a_O')`, by Newton-Euler at the mass centre:
///
/// ```text
/// v_c = v_O' + ω × c                    (velocity of the mass centre)
/// f   = m (a_O' + α × c + ω × v_c)      (m × its acceleration)
/// n   = c × f + I_c α + ω × (I_c ω)     (moment about O')
/// ```
///
/// Equal in exact arithmetic to the spatial product with
/// `I = (m, m c, I_c + m [c]ₓ[c]ₓᵀ)` (expand `[c]ₓ[c]ₓᵀ α = c × (α × c)`
/// and the Jacobi identity), with the `v_O' × m v_O'` term, zero in exact
/// arithmetic, never formed (see [`Inertia::bias_force`](crate::math::spatial::Inertia::bias_force)),
/// and without forming the inertia about O': about half the operations.
#[inline(always)]
fn newton_euler(m: f64, c: &Vector3<f64>, i_c: &Matrix3<f64>, v: &Motion, a: &Motion) -> Force {
    let w = &v.ang;
    let v_c = v.lin + w.cross(c);
    let f = (a.lin + a.ang.cross(c) + w.cross(&v_c)) * m;
    let n = c.cross(&f) + mat_vec(i_c, &a.ang) + w.cross(&mat_vec(i_c, w));
    Force { ang: n, lin: f }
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
