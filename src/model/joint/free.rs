//! The free joint (a floating base): any pose of the child-side joint frame.
//!
//! ```text
//! q = (p, w, x, y, z): p the child-side origin, parent joint-frame components; a quaternion
//! u = (v, ω): v = dp/dt (parent joint-frame components), ω child-side joint-frame components
//! X_joint(q) = (R(q), p)
//! S_i = (0, R_j e_i), S_{3+i} = (R_jc e_i, p_jc × R_jc e_i), i = 1..3
//! dp/dt = v, dq/dt = ½ q ⊗ (0, ω)
//! across-joint bias: v_t ×ᵐ v_r, with v_t = Σ S_i u_i, v_r = Σ S_{3+i} u_{3+i}
//! ```
//!
//! The bias: the translation columns are fixed in the parent, the rotation
//! columns in the child, so their rates differ by the relative twist; `Ṡ u`
//! is `v_parent ×ᵐ (S u)` (added by the pass) plus `v_t ×ᵐ v_r`.

use nalgebra::{Matrix3, Vector3};

use super::{Frames, quaternion};
use crate::spatial::{Motion, mat_mat, mat_vec};

pub(super) const NQ: usize = 7;
pub(super) const SPEED_LABELS: &[&str] = &["vx", "vy", "vz", "wx", "wy", "wz"];
/// Where the quaternion starts in the joint's coordinates.
pub(super) const QUATERNION_AT: usize = 3;

pub(super) fn neutral(q: &mut [f64]) {
    q.copy_from_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
}

/// `q` is the joint's slice of the normalized coordinates.
#[inline]
pub(super) fn place(r_j: &Matrix3<f64>, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    let t_j = Vector3::new(q[0], q[1], q[2]);
    let r = quaternion::rotation(&q[3..7]);
    (mat_mat(r_j, &r), mat_vec(r_j, &t_j))
}

/// [`place`] with `r_j` the identity (a free joint on the ground whose
/// joint frame is not rotated).
#[inline]
pub(super) fn place_in_ground(q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    (
        quaternion::rotation(&q[3..7]),
        Vector3::new(q[0], q[1], q[2]),
    )
}

#[inline]
pub(super) fn motion(f: &Frames, u: &[f64], partial: &mut [Motion]) -> (Motion, Motion) {
    let (v_trans, v_rot) = motion_parts(f, u, partial);
    // Translation directions are fixed in the parent, rotation axes in the
    // child: their rates differ by this term.
    (v_trans + v_rot, v_trans.cross_motion(&v_rot))
}

/// The partial twists, and `S u` in its two parts: the translation
/// `v_t = Σ S_i u_i` and the rotation `v_r = Σ S_{3+i} u_{3+i}` (each formed
/// directly rather than column by column).
#[inline(always)]
pub(super) fn motion_parts(f: &Frames, u: &[f64], partial: &mut [Motion]) -> (Motion, Motion) {
    for i in 0..3 {
        partial[i] = Motion::translation(f.r_j.column(i).into_owned());
        partial[3 + i] = Motion::rotation_about(f.r_jc.column(i).into_owned(), &f.p_jc);
    }
    let v_t = mat_vec(&f.r_j, &Vector3::new(u[0], u[1], u[2]));
    let w = mat_vec(&f.r_jc, &Vector3::new(u[3], u[4], u[5]));
    (Motion::translation(v_t), Motion::rotation_about(w, &f.p_jc))
}

#[inline]
pub(super) fn kinematic_equations(q: &[f64], u: &[f64], qdot: &mut [f64]) {
    qdot[..3].copy_from_slice(&u[..3]);
    quaternion::rate(&q[3..7], &u[3..6], &mut qdot[3..7]);
}

/// Translations add (their speeds are the rates of p), the quaternion turns.
pub(super) fn retract(q: &mut [f64], du: &[f64]) {
    for i in 0..3 {
        q[i] += du[i];
    }
    quaternion::turn(&mut q[3..7], &Vector3::new(du[3], du[4], du[5]));
}

/// Translations: `dξ/dt = v`; the rotation vector: `J_r(θ)⁻¹ ω`.
pub(super) fn chart_rates(xi: &[f64], u: &[f64], out: &mut [f64]) {
    out[..3].copy_from_slice(&u[..3]);
    quaternion::chart_rate(&xi[3..6], &u[3..6], &mut out[3..6]);
}
