//! The tangent-linear recursive Newton-Euler pass: the base pass (τ and the
//! quantities the tangents need) and one directional derivative per call,
//! O(n) each. The equations are in the module docs of
//! [`crate::derivatives`].

use nalgebra::{DMatrix, Vector3};

use crate::Model;
use crate::derivatives::TangentBuffers;
use crate::model::JointKind;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::KinematicsBuffers;

/// Which input a tangent direction moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Direction {
    /// The tangent coordinate of q (the body moves by `S_r`).
    Q,
    /// The speed `u_r`.
    U,
    /// The acceleration `du_r/dt`.
    Udot,
    /// Time at fixed q, u and du/dt (`r` is not read): every prescribed
    /// joint moves along its rate, its rate along its acceleration and its
    /// acceleration along its jerk (`TangentBuffers::jerk`), so body k moves
    /// by the prescribed part of its twist, `w_k` (the kinematics'
    /// `twist_remainder`). The force elements' time rate is the caller's.
    T,
}

/// The force elements' derivative data: the uniform field and the
/// generalized stiffness `∂F/∂δq` and damping `∂F/∂u`.
pub(crate) struct ElementTerms<'a> {
    pub field: Vector3<f64>,
    pub stiffness: &'a DMatrix<f64>,
    pub damping: &'a DMatrix<f64>,
}

/// Spatial force cross product `m ×* f`.
#[inline]
fn cross_force(m: &Motion, f: &Force) -> Force {
    Force {
        ang: m.ang.cross(&f.ang) + m.lin.cross(&f.lin),
        lin: m.ang.cross(&f.lin),
    }
}

#[inline]
fn minus(a: &Motion, b: &Motion) -> Motion {
    Motion {
        ang: a.ang - b.ang,
        lin: a.lin - b.lin,
    }
}

/// `δI y` for an inertia carried by the twist `s`:
/// `s ×* (I y) − I (s ×ᵐ y)`.
#[inline]
fn carried_inertia_times(i: &Inertia, s: &Motion, y: &Motion) -> Force {
    cross_force(s, &i.mul(y)) - i.mul(&s.cross_motion(y))
}

/// Whether column `local` of a joint of `kind` turns with the joint's own
/// motion (fixed in the child). A free joint's translations are fixed in
/// the parent; a 1-DOF column's rate along itself is `S ×ᵐ S = 0`, so it is
/// skipped.
#[inline]
pub(crate) fn fixed_in_child(kind: &JointKind, local: usize) -> bool {
    match kind {
        JointKind::Free => local >= 3,
        JointKind::Revolute { .. } | JointKind::Prismatic { .. } | JointKind::Fixed => false,
        _ => true,
    }
}

/// Whether `k` is body 0 on a free joint seen from the computation frame:
/// its translation speeds read zero in every twist (see the kinematics
/// pass).
#[inline]
fn frame_body(model: &Model, k: usize) -> bool {
    k == 0 && model.frame_root
}

/// The recursive Newton-Euler pass at `udot` with the applied forces
/// `external` (body wrenches) and `joint_forces` (per speed): fills the
/// inertias, accelerations and subtree wrenches of `b` and writes τ.
pub(crate) fn base_pass(
    model: &Model,
    kin: &KinematicsBuffers,
    external: &[Force],
    joint_forces: &[f64],
    udot: &[f64],
    b: &mut TangentBuffers,
    tau: &mut [f64],
) {
    let nb = model.bodies.len();
    for (k, j) in model.joints.iter().enumerate() {
        let mut a = kin.frame_bias_acceleration[k];
        if let Some(p) = j.parent {
            a += minus(&b.acceleration[p], &kin.frame_bias_acceleration[p]);
        }
        let speeds = j.u_offset..j.u_offset + j.nu;
        for (s, du) in kin.partial_twist[speeds.clone()].iter().zip(&udot[speeds]) {
            a += s.scaled(*du);
        }
        let inertia =
            Inertia::from_body(model.bodies[k].mass(), &kin.com[k], &kin.inertia_world[k]);
        b.inertia[k] = inertia;
        b.acceleration[k] = a;
        b.subtree_wrench[k] =
            inertia.mul(&a) + inertia.bias_force(&kin.frame_twist[k]) - external[k];
    }
    for k in (0..nb).rev() {
        let j = &model.joints[k];
        let f = b.subtree_wrench[k];
        for r in j.u_offset..j.u_offset + j.nu {
            tau[r] = kin.partial_twist[r].dot(&f) - joint_forces[r];
        }
        if let Some(p) = j.parent {
            b.subtree_wrench[p] += f;
        }
    }
}

/// Writes `∂τ/∂x_r` into `out` (length nu) for the direction `dir` of
/// speed index `r`, on the base pass's results in `b`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn directional(
    model: &Model,
    kin: &KinematicsBuffers,
    udot: &[f64],
    terms: &ElementTerms<'_>,
    b: &mut TangentBuffers,
    dir: Direction,
    r: usize,
    out: &mut [f64],
) {
    let nb = model.bodies.len();
    let time = dir == Direction::T;
    // The time direction reaches every body (w_k is zero off the prescribed
    // joints' subtrees) and has no speed r.
    let (j0, s_r) = if time {
        (0, Motion::ZERO)
    } else {
        (model.speed_body[r], kin.partial_twist[r])
    };
    let moves = dir == Direction::Q || time;
    let field = Motion {
        ang: Vector3::zeros(),
        lin: terms.field,
    };
    for k in 0..nb {
        let j = &model.joints[k];
        let parent_in = j.parent.is_some_and(|p| b.in_subtree[p]);
        let inside = time || k == j0 || (k > j0 && parent_in);
        b.in_subtree[k] = inside;
        if !inside {
            b.dv[k] = Motion::ZERO;
            b.da[k] = Motion::ZERO;
            b.df[k] = Force::ZERO;
            continue;
        }
        let (v_p, dv_p, da_p) = match j.parent {
            Some(p) => (kin.frame_twist[p], b.dv[p], b.da[p]),
            None => (Motion::ZERO, Motion::ZERO, Motion::ZERO),
        };
        let v_k = kin.frame_twist[k];
        let v_rel = minus(&v_k, &v_p);
        // The twist that carries body k: S_r along q_r, w_k along t (a
        // joint with speeds is not prescribed: it rides with its parent,
        // all its columns turning).
        let carrier = if time { kin.twist_remainder[k] } else { s_r };
        let in_frame = frame_body(model, k);
        let free = matches!(j.joint.kind, JointKind::Free) && !in_frame;
        let (mut dv_rel, mut d_su) = (Motion::ZERO, Motion::ZERO);
        // The free joint's translation and rotation parts of S u and their
        // tangents, for its bias v_t ×ᵐ v_r.
        let (mut v_t, mut v_r, mut dv_t, mut dv_r) =
            (Motion::ZERO, Motion::ZERO, Motion::ZERO, Motion::ZERO);
        for (local, c) in (j.u_offset..j.u_offset + j.nu).enumerate() {
            let s = kin.partial_twist[c];
            let ds = if moves && (time || k != j0 || fixed_in_child(&j.joint.kind, local)) {
                carrier.cross_motion(&s)
            } else {
                Motion::ZERO
            };
            // The computation frame translates with body 0: its translation
            // speeds enter no twist.
            let seen = !(in_frame && local < 3);
            let u_c = if seen { kin.u[c] } else { 0.0 };
            let du_c = if seen && dir == Direction::U && c == r {
                1.0
            } else {
                0.0
            };
            let part = ds.scaled(u_c) + s.scaled(du_c);
            dv_rel += part;
            if free {
                if local < 3 {
                    v_t += s.scaled(u_c);
                    dv_t += part;
                } else {
                    v_r += s.scaled(u_c);
                    dv_r += part;
                }
            }
            let dudot_c = if dir == Direction::Udot && c == r {
                1.0
            } else {
                0.0
            };
            d_su += ds.scaled(udot[c]) + s.scaled(dudot_c);
        }
        if moves && j.nu == 0 && j.joint.is_prescribed() {
            // A prescribed axis below j turns with the subtree (k ≠ j0: a
            // prescribed joint has no speed); along t it turns with its
            // parent, and its rate and acceleration advance.
            let axis = &kin.joint_axis[k];
            let turn = if time {
                j.parent.map_or(Motion::ZERO, |p| kin.twist_remainder[p])
            } else {
                s_r
            };
            let ds = turn.cross_motion(axis);
            let sample = &kin.joint_sample[k];
            dv_rel += ds.scaled(sample.velocity);
            d_su += ds.scaled(sample.acceleration);
            if time {
                dv_rel += axis.scaled(sample.acceleration);
                d_su += axis.scaled(b.jerk[k]);
            }
        }
        let mut da = da_p + dv_p.cross_motion(&v_rel) + v_p.cross_motion(&dv_rel) + d_su;
        if free {
            da += dv_t.cross_motion(&v_r) + v_t.cross_motion(&dv_r);
        }
        let dv = dv_p + dv_rel;
        let inertia = &b.inertia[k];
        let mut df = inertia.mul(&da)
            + cross_force(&dv, &inertia.mul(&v_k))
            + cross_force(&v_k, &inertia.mul(&dv));
        if moves {
            let a_rel = minus(&b.acceleration[k], &field);
            df += carried_inertia_times(inertia, &carrier, &a_rel)
                + cross_force(&v_k, &carried_inertia_times(inertia, &carrier, &v_k));
        }
        b.dv[k] = dv;
        b.da[k] = da;
        b.df[k] = df;
    }
    for k in (0..nb).rev() {
        let j = &model.joints[k];
        let df = b.df[k];
        let inside_moved = moves && b.in_subtree[k];
        let carrier = if time { kin.twist_remainder[k] } else { s_r };
        for (local, c) in (j.u_offset..j.u_offset + j.nu).enumerate() {
            let s = kin.partial_twist[c];
            let mut value = s.dot(&df);
            if inside_moved && (time || k != j0 || fixed_in_child(&j.joint.kind, local)) {
                value += carrier.cross_motion(&s).dot(&b.subtree_wrench[k]);
            }
            value -= match dir {
                Direction::Q => terms.stiffness[(c, r)],
                Direction::U => terms.damping[(c, r)],
                Direction::Udot | Direction::T => 0.0,
            };
            out[c] = value;
        }
        if let Some(p) = j.parent {
            b.df[p] += df;
        }
    }
}
