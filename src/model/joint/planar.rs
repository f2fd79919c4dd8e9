//! The planar joint (URDF's `planar`): translation in the plane through the
//! joint-frame origin normal to the unit axis `n`, and rotation about `n`,
//! with Pinocchio's `JointModelPlanar` conventions for the speeds.
//!
//! The plane's axes `(e₁, e₂)` (joint-frame components, `e₁ × e₂ = n`) are
//! the joint frame's x and y axes when `n = z`, and otherwise those axes
//! carried by a rule stated on [`plane_axes`]. With `R(θ) = Rot(n, θ)`:
//!
//! ```text
//! q = (x, y, θ): the child-side origin at x e₁ + y e₂ (parent joint frame), the angle θ about n
//! u = (v_x, v_y, ω): the velocity of the child-side origin relative to the parent is
//!     v_x e₁' + v_y e₂' along the child-side in-plane axes e₁' = R(θ) e₁, e₂' = R(θ) e₂;
//!     ω the angular velocity about n
//! X_joint(q) = (R(θ), x e₁ + y e₂)
//! S = [(0, e₁'), (0, e₂'), (n, p_jc × n)]   (world components in the pass)
//! dx/dt = cos θ v_x − sin θ v_y,  dy/dt = sin θ v_x + cos θ v_y,  dθ/dt = ω
//! across-joint bias: 0 (every column of S is fixed in the child)
//! ```
//!
//! For `n = z` these are Pinocchio's numbers: its `q = (x, y, cos θ, sin θ)`
//! holds the same x, y and θ = atan2(sin θ, cos θ), its `v` is this `u`.

use nalgebra::{Matrix3, Vector3};

use super::{Frames, JointData, revolute};
use crate::spatial::{Motion, mat_vec};

pub(super) const NQ: usize = 3;
pub(super) const SPEED_LABELS: &[&str] = &["vx", "vy", "wz"];

/// The in-plane axes `(e₁, e₂)` for the unit normal `n = (a, b, c)`: the
/// images of x and y under the smallest rotation taking z to n,
/// `R(n) = 1 + [k]× + [k]×² / (1 + c)` with `k = z × n`, for `c ≥ 0`; for
/// `c < 0`, `F R(F n)` with the half-turn about x `F = diag(1, −1, −1)`, so
/// `n = −z` gives `(x, −y)`. Either way `e₁ × e₂ = n`, and `n = z` gives
/// `(x, y)` exactly. (Any rule has a seam somewhere on the sphere; place
/// the joint frame with the parent placement to choose other axes.)
pub fn plane_axes(n: &Vector3<f64>) -> [Vector3<f64>; 2] {
    // The smallest rotation taking z to m (m.z ≥ 0), applied to x and y.
    let turn = |m: &Vector3<f64>| {
        let (a, b, c) = (m.x, m.y, m.z);
        let d = 1.0 / (1.0 + c);
        [
            Vector3::new(1.0 - a * a * d, -a * b * d, -a),
            Vector3::new(-a * b * d, 1.0 - b * b * d, -b),
        ]
    };
    if n.z >= 0.0 {
        turn(n)
    } else {
        // R = F M(F n) with the half-turn F = diag(1, −1, −1): F x = x, F y = −y.
        let flip = |v: Vector3<f64>| Vector3::new(v.x, -v.y, -v.z);
        let [e1, e2] = turn(&flip(*n));
        [flip(e1), flip(e2)]
    }
}

#[inline]
pub(super) fn place(j: &JointData, r_j: &Matrix3<f64>, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
    let [e1, e2] = &j.plane_axes;
    let r_jc = revolute::rotate(j, r_j, q[2]);
    (r_jc, mat_vec(r_j, &(e1 * q[0] + e2 * q[1])))
}

#[inline]
pub(super) fn motion(
    j: &JointData,
    f: &Frames,
    u: &[f64],
    partial: &mut [Motion],
) -> (Motion, Motion) {
    let [e1, e2] = &j.plane_axes;
    partial[0] = Motion::translation(mat_vec(&f.r_jc, e1));
    partial[1] = Motion::translation(mat_vec(&f.r_jc, e2));
    partial[2] = Motion::rotation_about(mat_vec(&f.r_j, &j.axis), &f.p_jc);
    let v_rel = partial[0].scaled(u[0]) + partial[1].scaled(u[1]) + partial[2].scaled(u[2]);
    // Ṡ u = v_child ×ᵐ (S u) = v_parent ×ᵐ (S u): the pass adds it all.
    (v_rel, Motion::ZERO)
}

#[inline]
pub(super) fn kinematic_equations(q: &[f64], u: &[f64], qdot: &mut [f64]) {
    let (s, c) = crate::math::trig::sin_cos(q[2]);
    qdot[0] = c * u[0] - s * u[1];
    qdot[1] = s * u[0] + c * u[1];
    qdot[2] = u[2];
}

/// `q ← q ⊕ δu`: the motion at the constant speeds δu for a unit time (the
/// exponential of SE(2)): `θ ← θ + φ`, `(x, y) ← (x, y) + R(θ) V(φ) (δv_x, δv_y)`
/// with `φ = δω` and `V(φ) = [[sin φ/φ, −(1 − cos φ)/φ], [(1 − cos φ)/φ, sin φ/φ]]`.
pub(super) fn retract(q: &mut [f64], du: &[f64]) {
    let phi = du[2];
    // (1 − cos φ)/φ as 2 sin²(φ/2)/φ: no cancellation for small φ.
    let (a, b) = if phi == 0.0 {
        (1.0, 0.0)
    } else {
        let h = (0.5 * phi).sin();
        (phi.sin() / phi, 2.0 * h * h / phi)
    };
    let (d0, d1) = (a * du[0] - b * du[1], b * du[0] + a * du[1]);
    let (s, c) = crate::math::trig::sin_cos(q[2]);
    q[0] += c * d0 - s * d1;
    q[1] += s * d0 + c * d1;
    q[2] += phi;
}

/// `dξ/dt` of the chart `q = q0 ⊕ ξ` of [`retract`], `ξ = (ρ, φ)`: in
/// complex notation for plane vectors, `dρ/dt = g v − ω h ρ`, `dφ/dt = ω`
/// with `g = (φ/2) cot(φ/2) + i φ/2` and `h = (g − 1)/φ` (the inverse right
/// Jacobian of SE(2)); series for small φ.
pub(super) fn chart_rates(xi: &[f64], u: &[f64], out: &mut [f64]) {
    let phi = xi[2];
    // a = (φ/2) cot(φ/2) and (a − 1)/φ, whose difference cancels for small φ.
    let (a, a1) = if phi.abs() < 0.06 {
        let p2 = phi * phi;
        (
            1.0 - p2 * (1.0 / 12.0 + p2 * (1.0 / 720.0 + p2 / 30240.0)),
            -phi * (1.0 / 12.0 + p2 * (1.0 / 720.0 + p2 / 30240.0)),
        )
    } else {
        let a = 0.5 * phi / (0.5 * phi).tan();
        (a, (a - 1.0) / phi)
    };
    let (g_re, g_im) = (a, 0.5 * phi);
    let (h_re, h_im) = (a1, 0.5);
    let w = u[2];
    out[0] = g_re * u[0] - g_im * u[1] - w * (h_re * xi[0] - h_im * xi[1]);
    out[1] = g_im * u[0] + g_re * u[1] - w * (h_im * xi[0] + h_re * xi[1]);
    out[2] = w;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rk4_unit_time(q0: &[f64; 3], u: &[f64; 3], steps: usize) -> [f64; 3] {
        let f = |q: &[f64; 3]| {
            let mut d = [0.0; 3];
            kinematic_equations(q, u, &mut d);
            d
        };
        let h = 1.0 / steps as f64;
        let mut q = *q0;
        for _ in 0..steps {
            let add = |q: &[f64; 3], k: &[f64; 3], s: f64| {
                [q[0] + s * k[0], q[1] + s * k[1], q[2] + s * k[2]]
            };
            let k1 = f(&q);
            let k2 = f(&add(&q, &k1, h / 2.0));
            let k3 = f(&add(&q, &k2, h / 2.0));
            let k4 = f(&add(&q, &k3, h));
            for i in 0..3 {
                q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        q
    }

    #[test]
    fn retract_integrates_the_kinematic_equations_at_constant_speeds() {
        let q0 = [0.4, -1.2, 0.7];
        for du in [
            [0.3, -0.5, 1.9],
            [0.3, -0.5, 1e-9],
            [-2.0, 0.1, -4.0],
            [1.0, 2.0, 0.0],
        ] {
            let mut q = q0;
            retract(&mut q, &du);
            let want = rk4_unit_time(&q0, &du, 2000);
            for i in 0..3 {
                assert!((q[i] - want[i]).abs() < 1e-12, "{du:?}: {q:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn chart_rates_are_the_rates_of_the_chart() {
        // d/dt (q0 ⊕ ξ(t)) with dξ/dt from chart_rates must be f(q, u).
        let q0 = [0.4, -1.2, 0.7];
        let u = [0.8, -0.3, 1.1];
        for xi in [
            [0.2, 0.5, 0.9],
            [0.2, 0.5, 0.05],
            [0.2, 0.5, 1e-7],
            [-0.3, 0.1, -2.5],
        ] {
            let mut rate = [0.0; 3];
            chart_rates(&xi, &u, &mut rate);
            let at = |s: f64| {
                let mut q = q0;
                let x: Vec<f64> = (0..3).map(|i| xi[i] + s * rate[i]).collect();
                retract(&mut q, &x);
                q
            };
            let h = 1e-5;
            let (qp, qm, q) = (at(h), at(-h), at(0.0));
            let mut f = [0.0; 3];
            kinematic_equations(&q, &u, &mut f);
            for i in 0..3 {
                let fd = (qp[i] - qm[i]) / (2.0 * h);
                assert!(
                    (fd - f[i]).abs() < 1e-9,
                    "ξ = {xi:?}, {i}: {fd} vs {}",
                    f[i]
                );
            }
        }
    }

    #[test]
    fn plane_axes_are_right_handed_and_orthonormal() {
        let z = plane_axes(&Vector3::z());
        assert_eq!(z, [Vector3::x(), Vector3::y()]);
        assert_eq!(plane_axes(&-Vector3::z()), [Vector3::x(), -Vector3::y()]);
        for n in [
            Vector3::x(),
            -Vector3::y(),
            Vector3::new(0.3, -0.5, 0.8).normalize(),
            Vector3::new(0.3, -0.5, -0.8).normalize(),
            Vector3::new(1e-9, 0.0, -1.0).normalize(),
        ] {
            let [e1, e2] = plane_axes(&n);
            assert!((e1.norm() - 1.0).abs() < 1e-15 && (e2.norm() - 1.0).abs() < 1e-15);
            assert!(e1.dot(&e2).abs() < 1e-15 && e1.dot(&n).abs() < 1e-15);
            assert!((e1.cross(&e2) - n).norm() < 1e-15, "{n}");
        }
    }
}
