//! The four-bar of `constraints_massless_coupler.rs` and its closed form,
//! shared by the tests that check the constrained evaluation and the
//! linearization against it (independent of the code under test).
//!
//! Crank OA (angle θ about the ground pivot O), a coupler at A that carries
//! a point mass and a slider along A's axis, and the rocker DB (angle φ),
//! closed at B in the plane. The loop `a e(θ) + b e(ψ) = d x̂ + c e(φ)`
//! gives ψ, φ by intersecting two circles; differentiating it gives
//! `φ̇ = k θ̇` and `φ̈ = k θ̈ + β`, and Kane's equation for θ is
//!
//! ```text
//! (I_1 + (m_A + m_s) a² + I_3 k²) θ̈ = τ_1 + k τ_3 − k I_3 β
//! ```
//!
//! with `I_1 = m_1 a²/3`, `I_3 = m_3 c²/3`, `τ_1 = −g (m_1 a/2 + (m_A +
//! m_s) a) cos θ` and `τ_3 = −g m_3 (c/2) cos φ`.

use kane::constraints::{BallClosure, ConstraintSet};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{Isometry3, Matrix2, Vector2, Vector3};

pub const G: f64 = 9.81;
/// Crank, coupler, rocker and ground lengths, m.
pub const A: f64 = 0.3;
pub const B: f64 = 1.0;
pub const C: f64 = 0.8;
pub const D: f64 = 1.0;
/// Crank, coupler (at A), slider and rocker masses, kg.
pub const M1: f64 = 1.0;
pub const MA: f64 = 0.2;
pub const MS: f64 = 0.1;
pub const M3: f64 = 0.8;

pub fn e(x: f64) -> Vector2<f64> {
    Vector2::new(x.cos(), x.sin())
}

pub fn e_perp(x: f64) -> Vector2<f64> {
    Vector2::new(-x.sin(), x.cos())
}

/// Coupler and rocker angles ψ, φ for the crank angle θ (B above the line AD).
pub fn positions(theta: f64) -> (f64, f64) {
    let pa = A * e(theta);
    let pd = Vector2::new(D, 0.0);
    let (dist, dir) = ((pd - pa).norm(), (pd - pa).normalize());
    // B is at distance b from A and c from D.
    let x = (B * B - C * C + dist * dist) / (2.0 * dist);
    let h = (B * B - x * x).sqrt();
    let perp = Vector2::new(-dir.y, dir.x);
    let pb = pa + dir * x + perp * h;
    let psi = (pb - pa).y.atan2((pb - pa).x);
    let phi = (pb - pd).y.atan2((pb - pd).x);
    (psi, phi)
}

/// The model (speeds: crank θ, coupler ψ − θ, slider z, rocker φ) and its
/// closure at B.
pub fn model() -> (Model, ConstraintSet) {
    let rod = |name: &str, mass: f64, len: f64| {
        Body::slender_rod(name, mass, len, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(len / 2.0, 0.0, 0.0))
            .unwrap()
    };
    let mut mb = ModelBuilder::new();
    let crank = mb
        .add_body(
            rod("crank", M1, A),
            Parent::Ground,
            Joint::revolute("O", Vector3::z()),
        )
        .unwrap();
    let coupler = mb
        .add_body(
            Body::point_mass("coupler", MA).unwrap(),
            crank,
            Joint::revolute("A", Vector3::z())
                .with_parent_placement(Isometry3::translation(A, 0.0, 0.0)),
        )
        .unwrap();
    mb.add_body(
        Body::point_mass("slider", MS).unwrap(),
        coupler,
        Joint::prismatic("along A", Vector3::z()),
    )
    .unwrap();
    let rocker = mb
        .add_body(
            rod("rocker", M3, C),
            Parent::Ground,
            Joint::revolute("D", Vector3::z())
                .with_parent_placement(Isometry3::translation(D, 0.0, 0.0)),
        )
        .unwrap();
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -G, 0.0),
    });
    let model = mb.build().unwrap();
    let closure = BallClosure::new(
        "B",
        coupler,
        Vector3::new(B, 0.0, 0.0),
        rocker,
        Vector3::new(C, 0.0, 0.0),
    )
    .in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(closure)]).unwrap();
    (model, set)
}

/// The closed form at crank angle θ and rate θ̇: the state `(q, u)` on the
/// constraints (slider at `z`, `ż`) and the accelerations of every speed.
pub fn closed_form(
    theta: f64,
    theta_dot: f64,
    z: f64,
    z_dot: f64,
) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (psi, phi) = positions(theta);
    // Velocity and acceleration analysis: [b e⊥(ψ), −c e⊥(φ)] (ψ', φ')ᵀ = rhs.
    let jac = Matrix2::from_columns(&[B * e_perp(psi), -C * e_perp(phi)]);
    let lu = jac.lu();
    let rates = lu.solve(&(-A * theta_dot * e_perp(theta))).unwrap();
    let (psi_dot, phi_dot) = (rates.x, rates.y);
    let k = lu.solve(&(-A * e_perp(theta))).unwrap();
    let bias = lu
        .solve(
            &(A * theta_dot.powi(2) * e(theta) + B * psi_dot.powi(2) * e(psi)
                - C * phi_dot.powi(2) * e(phi)),
        )
        .unwrap();
    let (i1, i3) = (M1 * A * A / 3.0, M3 * C * C / 3.0);
    let tau1 = -G * (M1 * A / 2.0 + (MA + MS) * A) * theta.cos();
    let tau3 = -G * M3 * C / 2.0 * phi.cos();
    let theta_ddot =
        (tau1 + k.y * tau3 - k.y * i3 * bias.y) / (i1 + (MA + MS) * A * A + i3 * k.y * k.y);
    let psi_ddot = k.x * theta_ddot + bias.x;
    let phi_ddot = k.y * theta_ddot + bias.y;
    (
        [theta, psi - theta, z, phi],
        [theta_dot, psi_dot - theta_dot, z_dot, phi_dot],
        [theta_ddot, psi_ddot - theta_ddot, 0.0, phi_ddot],
    )
}
