//! The revolute joint: rotation by the angle `q` about the unit axis `a`
//! (joint-frame components) through the joint-frame origin.
//!
//! ```text
//! X_joint(q) = (Rot(a, q), 0)     S = (a, p_j × a)   (rotation about a through p_j)
//! dq/dt = u                       across-joint bias: 0 (S is fixed in the parent)
//! ```

use nalgebra::{Matrix3, Vector3};

use super::{Frames, JointData, one_dof_motion};
use crate::motion::MotionSample;
use crate::spatial::{Motion, mat_mat, mat_vec};

pub(super) const NQ: usize = 1;
pub(super) const SPEED_LABELS: &[&str] = &["angle_rate"];

/// `r R_i(σ angle)` for a rotation about `σ e_i`, σ = ±1: only the other two
/// columns of `r` mix (`e_a -> c e_a + s e_b`, `e_b -> -s e_a + c e_b` with
/// `(i, a, b)` cyclic, `s = σ sin(angle)`, `c = cos(angle)`).
///
/// The same numbers as `r Rot(σ e_i, angle)` by the general formula: its
/// matrix has the entries `1`, `c`, `±s` exactly (and zeros), and every
/// entry of the product is the same two products added, in either order.
/// Only the sign of an entry that is exactly zero can differ.
#[inline(always)]
fn rotate_about_coordinate_axis(r: &Matrix3<f64>, i: usize, sign: f64, angle: f64) -> Matrix3<f64> {
    let (s, c) = crate::math::trig::sin_cos(angle);
    // Exact: σ = ±1 (the sine of −angle is not computed, so nothing relies
    // on the library's sine being odd).
    let s = s * sign;
    // One arm per axis: constant column indices (no division, no index
    // checks in the hot path); the same arithmetic in each.
    match i {
        0 => mix_columns::<1, 2>(r, s, c),
        1 => mix_columns::<2, 0>(r, s, c),
        _ => mix_columns::<0, 1>(r, s, c),
    }
}

/// `r` with columns `A, B` replaced by `c e_A + s e_B` and `c e_B − s e_A`.
#[inline(always)]
fn mix_columns<const A: usize, const B: usize>(r: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let col = |j: usize| Vector3::new(r[(0, j)], r[(1, j)], r[(2, j)]);
    let (col_a, col_b) = (col(A), col(B));
    let mut out = *r;
    out.set_column(A, &(col_a * c + col_b * s));
    out.set_column(B, &(col_b * c - col_a * s));
    out
}

/// `r_j Rot(a, angle)` for the joint's unit axis `a` (also the planar
/// joint's normal): two columns mixed when `a` is a coordinate axis or its
/// opposite.
#[inline(always)]
pub(super) fn rotate(j: &JointData, r_j: &Matrix3<f64>, angle: f64) -> Matrix3<f64> {
    match j.coordinate_axis {
        Some((i, sign)) => rotate_about_coordinate_axis(r_j, i, sign, angle),
        None => mat_mat(r_j, &axis_angle(&j.axis, angle)),
    }
}

/// `Rot(a, angle)` for a unit axis `a` by Rodrigues' formula
/// `c I + (1 − c) a aᵀ + s [a]×` (the terms as nalgebra's
/// `Rotation3::from_axis_angle` groups them, the identity at angle 0),
/// with the crate's sine and cosine ([`crate::math::trig`]), which
/// generated code takes too.
#[inline]
pub(super) fn axis_angle(a: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    if angle == 0.0 {
        return Matrix3::identity();
    }
    let (ux, uy, uz) = (a.x, a.y, a.z);
    let (sqx, sqy, sqz) = (ux * ux, uy * uy, uz * uz);
    let (sin, cos) = crate::math::trig::sin_cos(angle);
    let one_m_cos = 1.0 - cos;
    Matrix3::new(
        sqx + (1.0 - sqx) * cos,
        ux * uy * one_m_cos - uz * sin,
        ux * uz * one_m_cos + uy * sin,
        ux * uy * one_m_cos + uz * sin,
        sqy + (1.0 - sqy) * cos,
        uy * uz * one_m_cos - ux * sin,
        ux * uz * one_m_cos - uy * sin,
        uy * uz * one_m_cos + ux * sin,
        sqz + (1.0 - sqz) * cos,
    )
}

#[inline]
pub(super) fn place(
    j: &JointData,
    r_j: &Matrix3<f64>,
    sample: &MotionSample,
) -> (Matrix3<f64>, Vector3<f64>) {
    (rotate(j, r_j, sample.position), Vector3::zeros())
}

#[inline]
pub(super) fn motion(
    j: &JointData,
    f: &Frames,
    sample: &MotionSample,
    partial_twist: &mut [Motion],
    axis: &mut Motion,
) -> (Motion, Motion) {
    let s = Motion::rotation_about(mat_vec(&f.r_j, &j.axis), &f.p_j);
    one_dof_motion(j, s, sample, partial_twist, axis)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::joint::Joint;
    use nalgebra::{Rotation3, Unit};

    /// Rodrigues' formula with the crate's sines is nalgebra's rotation to
    /// round-off (the two sines differ by at most an ulp), orthonormal, and
    /// the identity at zero.
    #[test]
    fn axis_angle_is_the_rotation_about_the_axis() {
        let axes = [
            Vector3::new(0.0, -1.0, 1e-3).normalize(),
            Vector3::new(0.3, 0.4, -0.5).normalize(),
            Vector3::new(-0.8, 0.1, 0.2).normalize(),
        ];
        for a in &axes {
            assert_eq!(axis_angle(a, 0.0), Matrix3::identity());
            for angle in [0.7, -2.9, 1e-9, 40.0, 1e4] {
                let m = axis_angle(a, angle);
                let want = *Rotation3::from_axis_angle(&Unit::new_unchecked(*a), angle).matrix();
                assert!(
                    (m - want).abs().max() <= 4.0 * f64::EPSILON,
                    "{a:?} {angle}"
                );
                assert!(
                    (m.transpose() * m - Matrix3::identity()).abs().max() <= 8.0 * f64::EPSILON
                );
                // The axis is fixed, and a turn by −angle undoes it.
                assert!((m * a - a).abs().max() <= 4.0 * f64::EPSILON);
                let back = axis_angle(a, -angle) * m;
                assert!((back - Matrix3::identity()).abs().max() <= 8.0 * f64::EPSILON);
            }
        }
    }

    /// The two-column rotation about `±e_i` gives the general axis-angle
    /// formula's numbers (zeros compared by value), and the fast path is
    /// taken for the six signed coordinate axes only.
    #[test]
    fn signed_coordinate_axes_match_the_axis_angle_formula() {
        let r = *Rotation3::from_euler_angles(0.3, -1.1, 2.4).matrix();
        for i in 0..3 {
            for sign in [1.0, -1.0] {
                let axis = Vector3::ith(i, sign);
                let j = JointData::new(Joint::revolute("j", axis), None, 0, 0).unwrap();
                assert_eq!(j.coordinate_axis, Some((i, sign)));
                for angle in [0.0, 0.7, -2.9, 1e-9, 40.0] {
                    let fast = rotate(&j, &r, angle);
                    let general = mat_mat(&r, &axis_angle(&axis, angle));
                    assert_eq!(fast, general, "axis {axis:?} angle {angle}");
                }
            }
        }
        let tilted = JointData::new(
            Joint::revolute("j", Vector3::new(0.0, -1.0, 1e-3)),
            None,
            0,
            0,
        );
        assert_eq!(tilted.unwrap().coordinate_axis, None);
    }
}
