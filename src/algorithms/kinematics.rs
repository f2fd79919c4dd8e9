//! The kinematics pass: one sweep from the root outwards (parents before
//! children) that places every body, forms its twist and the partial twist of
//! every generalized speed, and the velocity-product (bias) accelerations.
//! The public view of its results is [`crate::kinematics::Kinematics`], whose
//! module docs state the partial velocity tables it fills.

use nalgebra::{Matrix3, Vector3};

use crate::Model;
use crate::model::EvalError;
use crate::model::joint::Frames;
use crate::model::view::check_finite;
use crate::model::{Drive, check_len};
use crate::motion::MotionSample;
use crate::spatial::{Motion, mat_mat, mat_vec, rotate_inertia};
use crate::workspace::KinematicsBuffers;

/// The kinematics pass (see the module docs of [`crate::kinematics`]). Fills `buf` at `(t, q, u)`.
pub(crate) fn forward_pass(
    model: &Model,
    buf: &mut KinematicsBuffers,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    pass::<false>(model, buf, t, q, u)
}

/// The kinematics pass at rest: the configuration at `(t, q)` (prescribed
/// joints at their prescribed positions at `t`) with every speed `u` (the
/// caller passes zeros) and every prescribed rate and acceleration zero, so
/// every twist and bias acceleration is zero. The generalized gravity's
/// kinematics.
pub(crate) fn forward_pass_at_rest(
    model: &Model,
    buf: &mut KinematicsBuffers,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    pass::<true>(model, buf, t, q, u)
}

/// The pass itself; `AT_REST` (a constant, so the hot path carries no test)
/// zeroes the prescribed rates and accelerations after sampling.
#[inline(always)]
fn pass<const AT_REST: bool>(
    model: &Model,
    buf: &mut KinematicsBuffers,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    check_len("q", model.nq, q.len())?;
    check_len("u", model.nu, u.len())?;
    if !t.is_finite() {
        return Err(EvalError::NonFiniteState {
            what: "t",
            index: 0,
            value: t,
        });
    }
    check_finite("q", q)?;
    check_finite("u", u)?;
    buf.t = t;
    buf.q.copy_from_slice(q);
    // Quaternions are normalized on use; the view reports what was used.
    model.normalize_quaternions(&mut buf.q)?;
    buf.u.copy_from_slice(u);
    // The computation frame (see `KinematicsBuffers::frame_twist`): with
    // body 0 on a free joint to the ground it translates with that joint's
    // translation, found at body 0 below.
    buf.frame_velocity = Vector3::zeros();

    // The per-body buffers as slices of one length, borrowed apart: the
    // loop then indexes local slices (no reloads of the vectors through
    // `buf`, no bounds checks on `k`).
    let nb = model.bodies.len();
    let joints = &model.joints[..nb];
    let bodies = &model.bodies[..nb];
    let KinematicsBuffers {
        q: q_used,
        origin,
        frame_velocity,
        root_point,
        rotation,
        position,
        com,
        inertia_world,
        twist,
        frame_twist,
        twist_remainder,
        frame_bias_acceleration,
        joint_sample,
        joint_axis,
        partial_twist,
        ..
    } = buf;
    let q_used: &[f64] = q_used;
    let (rotation, position, com) = (&mut rotation[..nb], &mut position[..nb], &mut com[..nb]);
    let (inertia_world, twist) = (&mut inertia_world[..nb], &mut twist[..nb]);
    let (frame_twist, twist_remainder) = (&mut frame_twist[..nb], &mut twist_remainder[..nb]);
    let frame_bias_acceleration = &mut frame_bias_acceleration[..nb];
    let (joint_sample, joint_axis) = (&mut joint_sample[..nb], &mut joint_axis[..nb]);

    for (k, j) in joints.iter().enumerate() {
        // Parent frame, relative to O'. The ground sits at -O'; O' is found
        // from body 0 below, so body 0 is placed in absolute terms first.
        let (r_par, p_par, tw_par, ftw_par, tw_rem_par, a0_par) = match j.parent {
            Some(p) => (
                rotation[p],
                position[p],
                twist[p],
                frame_twist[p],
                twist_remainder[p],
                frame_bias_acceleration[p],
            ),
            None => {
                let ground = if k == 0 { Vector3::zeros() } else { -*origin };
                // Only body 0's subtree is seen from the computation frame
                // (body 0's own translation is the frame's: it is read as
                // zero below); other trees on the ground stay in E, where
                // they move slowly. Each body's inertial wrench is the same
                // in either frame, so the trees' wrenches still add.
                (
                    Matrix3::identity(),
                    ground,
                    Motion::ZERO,
                    Motion::ZERO,
                    Motion::ZERO,
                    Motion::ZERO,
                )
            }
        };
        let r_j = if j.parent_rotation_is_identity {
            r_par
        } else {
            mat_mat(&r_par, &j.parent_rotation)
        };
        let mut p_j = p_par + mat_vec(&r_par, &j.parent_translation);

        // 1-DOF coordinate value and rate (prescribed or free).
        let sample = match (&j.joint.drive, j.nq) {
            (Drive::Prescribed(m), _) => {
                let mut s = m.sample(t);
                if !s.is_finite() {
                    return Err(EvalError::NonFiniteInput {
                        source_name: format!("prescribed motion of joint `{}`", j.joint.name),
                        t,
                    });
                }
                if AT_REST {
                    s.velocity = 0.0;
                    s.acceleration = 0.0;
                }
                s
            }
            (Drive::Free, 1) => MotionSample {
                position: q[j.q_offset],
                velocity: u[j.u_offset],
                acceleration: 0.0,
            },
            _ => MotionSample::default(),
        };
        joint_sample[k] = sample;

        // Child-side joint frame: its orientation, and the joint's own
        // displacement of its origin from the joint frame's.
        let (r_jc, joint_displacement) = j.place(&r_j, q_used, &sample);
        let r_k = if j.child_rotation_is_identity {
            r_jc
        } else {
            mat_mat(&r_jc, &j.child_rotation)
        };
        let child_offset = mat_vec(&r_jc, &j.child_translation);
        let (p_jc, p_k);
        if k == 0 {
            // O' := body 0's origin. Positions relative to it are formed from
            // the relative offsets alone, never as differences of absolute
            // positions, so no digit is lost however far the body is.
            *origin = p_j + joint_displacement + child_offset;
            p_k = Vector3::zeros();
            p_jc = -child_offset;
            p_j = p_jc - joint_displacement;
        } else {
            p_jc = p_j + joint_displacement;
            p_k = p_jc + child_offset;
        }

        // Motion subspace columns, relative twist, across-joint bias (the
        // joint room, `crate::model::joint`).
        let frames = Frames {
            r_j,
            r_jc,
            p_j,
            p_jc,
        };
        // Body 0 on a free joint: in the computation frame its translation
        // speeds read zero, so its twist there is its rotation `v_r` alone
        // and its across-joint bias `v_t ×ᵐ v_r` vanishes; no product with
        // the (orbital) translation velocity is formed. Both twists come
        // from one evaluation of the joint's motion. (Adding `v_t = 0` and
        // the bias's signed zeros, as a second evaluation with the
        // translation speeds zeroed did, changes no bit: the parent terms
        // are +0, and +0 + (±0) = +0.)
        let (v_rel, v_rel_f, a_local_f);
        if k == 0 && model.frame_root {
            let (v_trans, v_rot) = j.free_root_motion(&frames, u, partial_twist);
            *frame_velocity = v_trans.lin;
            *root_point = p_jc;
            v_rel = v_trans + v_rot;
            v_rel_f = v_rot;
            a_local_f = Motion::ZERO;
        } else {
            (v_rel, a_local_f) = j.motion(&frames, u, &sample, partial_twist, &mut joint_axis[k]);
            v_rel_f = v_rel;
        }
        let body = &bodies[k];
        rotation[k] = r_k;
        position[k] = p_k;
        com[k] = p_k + mat_vec(&r_k, body.center_of_mass());
        inertia_world[k] = rotate_inertia(&r_k, body.inertia());
        twist[k] = tw_par + v_rel;
        frame_twist[k] = ftw_par + v_rel_f;
        twist_remainder[k] = if j.joint.is_prescribed() {
            tw_rem_par + v_rel
        } else {
            tw_rem_par
        };
        // d/dt (S q̇) = S q̈ + Ṡ q̇ with Ṡ q̇ = v_parent ×ᵐ (S q̇) (+ a_local).
        // In the computation frame (the same as E without a free root).
        frame_bias_acceleration[k] = a0_par + ftw_par.cross_motion(&v_rel_f) + a_local_f;
    }
    Ok(())
}
