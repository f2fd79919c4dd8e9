//! Unit-quaternion attitudes, shared by the free and spherical joints: the
//! rotation matrix, the kinematic equation `dq/dt = ½ q ⊗ (0, ω)`, the
//! normalization, the retraction `q ⊗ exp(θ/2)` and the inverse right
//! Jacobian of the rotation-vector chart. Quaternions are stored (w, x, y, z).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The rotation matrix of the unit quaternion (w, x, y, z) at `q[..4]`.
#[inline]
pub(super) fn rotation(q: &[f64]) -> Matrix3<f64> {
    let unit = Quaternion::new(q[0], q[1], q[2], q[3]);
    *UnitQuaternion::new_unchecked(unit)
        .to_rotation_matrix()
        .matrix()
}

/// `dq/dt = ½ q ⊗ (0, ω)` for `q = q[..4]` and ω = `w[..3]` (child-side
/// components), written out.
///
/// The quaternion as given, not q/|q|: ½ q ⊗ (0, ω) is orthogonal to q, so
/// |q| stays constant and q/|q| turns at ω whatever |q| is (with q/|q| here,
/// q/|q| would turn at ω/|q|).
#[inline]
pub(super) fn rate(q: &[f64], w: &[f64], qdot: &mut [f64]) {
    let (qw, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (p, r, s) = (w[0], w[1], w[2]);
    qdot[0] = 0.5 * (-x * p - y * r - z * s);
    qdot[1] = 0.5 * (qw * p + y * s - z * r);
    qdot[2] = 0.5 * (qw * r + z * p - x * s);
    qdot[3] = 0.5 * (qw * s + x * r - y * p);
}

/// Divides the quaternion `q[..4]` by its norm; `Err(norm)` when the norm is
/// not finite or at most `sqrt(f64::MIN_POSITIVE)` (no attitude).
#[inline]
pub(crate) fn normalize(q: &mut [f64]) -> Result<(), f64> {
    let n = q[..4].iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
        return Err(n);
    }
    q[..4].iter_mut().for_each(|x| *x /= n);
    Ok(())
}

/// `q ← q ⊗ exp(θ / 2)` for the quaternion `q[..4]` (θ in the child-side
/// frame, as the angular velocity of the speeds), renormalized: the attitude
/// after turning at the constant angular velocity θ for a unit time.
pub(super) fn turn(q: &mut [f64], theta: &Vector3<f64>) {
    let base = Quaternion::new(q[0], q[1], q[2], q[3]);
    let turned = UnitQuaternion::new_normalize(base) * UnitQuaternion::from_scaled_axis(*theta);
    let c = turned.into_inner().coords; // (x, y, z, w)
    q[0] = c.w;
    q[1] = c.x;
    q[2] = c.y;
    q[3] = c.z;
}

/// `dθ/dt = J_r(θ)⁻¹ ω` for the chart `q = q0 ⊗ exp(θ/2)` (see [`turn`]),
/// with `J_r(θ)⁻¹ = 1 + ½[θ]× + (1/θ² − (1 + cos θ)/(2 θ sin θ)) [θ]×²` and
/// the series `1/12 + θ²/720` of the last coefficient for small θ.
pub(super) fn chart_rate(theta: &[f64], w: &[f64], out: &mut [f64]) {
    let theta = Vector3::new(theta[0], theta[1], theta[2]);
    let w = Vector3::new(w[0], w[1], w[2]);
    let rate = inverse_right_jacobian(&theta) * w;
    out[..3].copy_from_slice(rate.as_slice());
}

fn inverse_right_jacobian(theta: &Vector3<f64>) -> Matrix3<f64> {
    let th = theta.norm();
    let k = theta.cross_matrix();
    let c = if th < 1e-4 {
        1.0 / 12.0 + th * th / 720.0
    } else {
        1.0 / (th * th) - (1.0 + th.cos()) / (2.0 * th * th.sin())
    };
    Matrix3::identity() + k * 0.5 + k * k * c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_right_jacobian_inverts_the_right_jacobian() {
        // J_r(θ) = 1 − (1 − cos θ)/θ² [θ]× + (θ − sin θ)/θ³ [θ]×² (Chirikjian).
        for theta in [
            Vector3::<f64>::new(0.3, -0.2, 0.5),
            Vector3::new(1e-5, 2e-5, -1e-5),
        ] {
            let th = theta.norm();
            let k = theta.cross_matrix();
            let jr = Matrix3::identity() - k * ((1.0 - th.cos()) / (th * th))
                + k * k * ((th - th.sin()) / (th * th * th));
            let err = (inverse_right_jacobian(&theta) * jr - Matrix3::identity()).norm();
            assert!(err < 1e-9, "{err:e}");
        }
    }

    #[test]
    fn small_angle_series_inverts_the_right_jacobian_to_round_off() {
        // Below θ = 1e-4 the last coefficient is its series; J_r is formed
        // here without cancellation (1 − cos θ = 2 sin²(θ/2), and
        // (θ − sin θ)/θ³ = 1/6 − θ²/120 + θ⁴/5040), so the product is the
        // identity to round-off, far below the θ²/12 ≈ 1e-9 of a wrong
        // series coefficient.
        for theta in [
            Vector3::<f64>::new(1e-5, 2e-5, -1e-5),
            Vector3::new(5e-5, -3e-5, 6e-5),
        ] {
            let th = theta.norm();
            let k = theta.cross_matrix();
            let s = (th / 2.0).sin();
            let jr = Matrix3::identity() - k * (2.0 * s * s / (th * th))
                + k * k * (1.0 / 6.0 - th * th / 120.0 + th.powi(4) / 5040.0);
            let err = (inverse_right_jacobian(&theta) * jr - Matrix3::identity()).norm();
            assert!(err < 4e-15, "{err:e}");
        }
    }
}
