//! Conversions of the URDF values into kane's.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::description::Pose;

/// A URDF pose: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
/// The numbers are finite (checked by the reader).
pub(super) fn pose(p: &Pose) -> Isometry3<f64> {
    let [roll, pitch, yaw] = p.rpy;
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
    Isometry3::from_parts(Translation3::from(Vector3::from(p.xyz)), rotation)
}

/// Composes two placements, renormalizing the quaternion so that long
/// chains of welded frames stay within the builder's unit-norm check.
pub(super) fn compose(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Isometry3<f64> {
    let c = a * b;
    Isometry3::from_parts(
        c.translation,
        UnitQuaternion::new_normalize(c.rotation.into_inner()),
    )
}
