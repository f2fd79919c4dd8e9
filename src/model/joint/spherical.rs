//! The spherical (ball) joint: any rotation about the joint-frame origin.
//!
//! ```text
//! q = (w, x, y, z), a quaternion (normalized on use)    u = ω, child-side joint-frame components
//! X_joint(q) = (R(q), 0)           S_i = (R_jc e_i, p_jc × R_jc e_i), i = 1..3
//! dq/dt = ½ q ⊗ (0, ω)             across-joint bias: 0 (S is fixed in the child)
//! ```

use nalgebra::{Matrix3, Vector3};

use super::{Frames, quaternion};
use crate::spatial::{Motion, mat_mat};

pub(super) const NQ: usize = 4;
pub(super) const SPEED_LABELS: &[&str] = &["wx", "wy", "wz"];
/// Where the quaternion starts in the joint's coordinates.
pub(super) const QUATERNION_AT: usize = 0;

pub(super) fn neutral(q: &mut [f64]) {
    q.copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
}

/// `q` is the joint's slice of the normalized coordinates.
#[inline]
pub(super) fn place(r_j: &Matrix3<f64>, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    (mat_mat(r_j, &quaternion::rotation(q)), Vector3::zeros())
}

#[inline]
pub(super) fn motion(f: &Frames, u: &[f64], partial: &mut [Motion]) -> (Motion, Motion) {
    let mut v_rel = Motion::ZERO;
    for i in 0..3 {
        let s_a = Motion::rotation_about(f.r_jc.column(i).into_owned(), &f.p_jc);
        partial[i] = s_a;
        v_rel += s_a.scaled(u[i]);
    }
    (v_rel, Motion::ZERO)
}

#[inline]
pub(super) fn kinematic_equations(q: &[f64], u: &[f64], qdot: &mut [f64]) {
    quaternion::rate(q, u, qdot);
}

pub(super) fn retract(q: &mut [f64], du: &[f64]) {
    quaternion::turn(q, &Vector3::new(du[0], du[1], du[2]));
}

pub(super) fn chart_rates(xi: &[f64], u: &[f64], out: &mut [f64]) {
    quaternion::chart_rate(xi, u, out);
}
