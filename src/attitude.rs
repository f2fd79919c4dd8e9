//! Attitude helpers: body-fixed 1-2-3 Euler angles and quaternions.
//!
//! Body-fixed 1-2-3 angles `(φ, θ, ψ)` give `R = Rx(φ) Ry(θ) Rz(ψ)` with active
//! rotations, `R` mapping body components to inertial ones. (nalgebra's
//! `from_euler_angles(r, p, y)` builds `Rz(y) Ry(p) Rx(r)`, a different
//! sequence.) The angles are singular at `θ = ±90°`: compare attitudes by
//! [`rotation_angle_between`], never by Euler angles.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// `R = Rx(phi) Ry(theta) Rz(psi)` as a unit quaternion (w, x, y, z), angles in rad.
pub fn quaternion_from_euler_123(phi: f64, theta: f64, psi: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), phi)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), psi)
}

/// The body-fixed 1-2-3 angles `(phi, theta, psi)` of `r`, rad, with
/// `theta` in [−π/2, π/2]:
/// `theta = asin R[0][2]`, `phi = atan2(−R[1][2], R[2][2])`,
/// `psi = atan2(−R[0][1], R[0][0])`.
pub fn euler_123_from_rotation(r: &Rotation3<f64>) -> (f64, f64, f64) {
    let m = r.matrix();
    let theta = m[(0, 2)].clamp(-1.0, 1.0).asin();
    let phi = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let psi = (-m[(0, 1)]).atan2(m[(0, 0)]);
    (phi, theta, psi)
}

/// The angle of the rotation taking `a` to `b`, rad, in [0, π]; insensitive to
/// the quaternions' signs and accurate for tiny angles (atan2 form, not acos).
pub fn rotation_angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let d = a.inverse() * b;
    let (w, v) = (d.scalar().abs(), d.vector().norm());
    2.0 * v.atan2(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn seed_orientation_matches_space_robot_md() {
        // SPACE_ROBOT.md: qx(45°) qy(-84°) qz(6°) = (0.699036781954006, ...).
        let d = std::f64::consts::PI / 180.0;
        let q = quaternion_from_euler_123(45.0 * d, -84.0 * d, 6.0 * d);
        let expected = [
            0.699036781954006,
            0.25164558446320373,
            -0.6322326369449692,
            -0.21978164181107326,
        ];
        for (got, want) in [q.w, q.i, q.j, q.k].iter().zip(expected) {
            assert_relative_eq!(*got, want, epsilon = 2e-16);
        }
    }

    #[test]
    fn euler_angles_round_trip() {
        let (phi, theta, psi) = (0.3, -1.2, 2.9);
        let r = quaternion_from_euler_123(phi, theta, psi).to_rotation_matrix();
        let back = euler_123_from_rotation(&r);
        assert_relative_eq!(back.0, phi, epsilon = 1e-14);
        assert_relative_eq!(back.1, theta, epsilon = 1e-14);
        assert_relative_eq!(back.2, psi, epsilon = 1e-14);
    }

    #[test]
    fn rotation_angle_is_sign_blind_and_small_angle_accurate() {
        let a = quaternion_from_euler_123(0.1, 0.2, 0.3);
        let b = a * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 1e-10);
        assert_relative_eq!(rotation_angle_between(&a, &b), 1e-10, max_relative = 1e-6);
        let neg = UnitQuaternion::new_unchecked(-b.into_inner());
        assert_relative_eq!(rotation_angle_between(&a, &neg), 1e-10, max_relative = 1e-6);
    }
}
