//! The prismatic joint: translation by `q` along the unit axis `a`
//! (joint-frame components).
//!
//! ```text
//! X_joint(q) = (1, q a)           S = (0, a)   (translation along a)
//! dq/dt = u                       across-joint bias: 0 (S is fixed in the parent)
//! ```

use nalgebra::{Matrix3, Vector3};

use super::{Frames, JointData, one_dof_motion};
use crate::motion::MotionSample;
use crate::spatial::{Motion, mat_vec};

pub(super) const NQ: usize = 1;
pub(super) const SPEED_LABELS: &[&str] = &["rate"];

#[inline]
pub(super) fn place(
    j: &JointData,
    r_j: &Matrix3<f64>,
    sample: &MotionSample,
) -> (Matrix3<f64>, Vector3<f64>) {
    (*r_j, mat_vec(r_j, &(j.axis * sample.position)))
}

#[inline]
pub(super) fn motion(
    j: &JointData,
    f: &Frames,
    sample: &MotionSample,
    partial_twist: &mut [Motion],
    axis: &mut Motion,
) -> (Motion, Motion) {
    let s = Motion::translation(mat_vec(&f.r_j, &j.axis));
    one_dof_motion(j, s, sample, partial_twist, axis)
}
