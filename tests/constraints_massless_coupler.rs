//! A closed loop whose tree mass matrix is singular while its constrained
//! mass matrix `Nᵀ M N` is positive definite: a four-bar whose coupler has
//! no inertia of its own (its mass sits on its pin A, and a point mass
//! sliding along the pin's axis hangs from it), so the coupler's relative
//! rotation moves no inertia and the tree's `M` has a zero pivot. The loop
//! moves the coupler only together with the crank and the rocker, so the
//! constrained equations are well posed.
//!
//! Reference (independent of the code under test): the four-bar's closed
//! form. The loop `a e(θ) + b e(ψ) = d x̂ + c e(φ)` gives the coupler and
//! rocker angles by intersecting two circles; differentiating it gives
//! `φ̇ = k θ̇` and `φ̈ = k θ̈ + β` (2 x 2 linear solves); with one degree of
//! freedom in the plane (and the slider's free, force-free `z`), Kane's
//! equation for θ is
//!
//! ```text
//! (I_1 + (m_A + m_s) a² + I_3 k²) θ̈ = τ_1 + k τ_3 − k I_3 β,    z̈ = 0
//! ```
//!
//! with `I_1 = m_1 a²/3`, `I_3 = m_3 c²/3` (slender rods about their ends),
//! `τ_1 = −g (m_1 a/2 + (m_A + m_s) a) cos θ` and `τ_3 = −g m_3 (c/2) cos φ`
//! the gravity moments about the pivots (the coupler's two point masses
//! move with A).

use kane::constraints::{BallClosure, ConstraintSet, ConstraintWorkspace};
use kane::{Body, EvalError, Joint, ModelBuilder, Parent, UniformGravity, Workspace};
use nalgebra::{Isometry3, Matrix2, Vector2, Vector3};

const G: f64 = 9.81;
/// Crank, coupler, rocker and ground lengths, m.
const A: f64 = 0.3;
const B: f64 = 1.0;
const C: f64 = 0.8;
const D: f64 = 1.0;
/// Crank, coupler (at A), slider and rocker masses, kg.
const M1: f64 = 1.0;
const MA: f64 = 0.2;
const MS: f64 = 0.1;
const M3: f64 = 0.8;

fn e(x: f64) -> Vector2<f64> {
    Vector2::new(x.cos(), x.sin())
}

fn e_perp(x: f64) -> Vector2<f64> {
    Vector2::new(-x.sin(), x.cos())
}

/// Coupler and rocker angles ψ, φ for the crank angle θ (B above the line AD).
fn positions(theta: f64) -> (f64, f64) {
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

#[test]
fn a_coupler_without_inertia_evaluates_and_matches_the_closed_form() {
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

    let (theta, theta_dot, z, z_dot) = (60f64.to_radians(), 1.7, 0.2, 0.3);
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
    let expected = [theta_ddot, psi_ddot - theta_ddot, 0.0, phi_ddot];

    let q = [theta, psi - theta, z, phi];
    let u = [theta_dot, psi_dot - theta_dot, z_dot, phi_dot];
    // The premise: the tree alone is singular (the coupler's speed).
    let mut ws = Workspace::new(&model);
    let mut udot = [0.0; 4];
    match model.udot(&mut ws, 0.0, &q, &u, &mut udot) {
        Err(EvalError::MassMatrixNotPositiveDefinite { joint, .. }) => assert_eq!(joint, "A"),
        other => panic!("the tree's M should be singular at the coupler: {other:?}"),
    }

    let mut cws = ConstraintWorkspace::new(&model, &set).unwrap();
    let eval = set.evaluate(&model, &mut cws, 0.0, &q, &u).unwrap();
    // The closed-form state is on the constraints (the geometry agrees).
    assert!(
        eval.velocity_residual() < 1e-14,
        "{}",
        eval.velocity_residual()
    );
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (r, (got, want)) in eval.udot().iter().zip(&expected).enumerate() {
        // Round-off of a 2 x 2 reduced solve: a few ulps of the largest term.
        assert!(
            (got - want).abs() < 1e-13 * scale,
            "speed {r}: {got:e} vs {want:e} (scale {scale:e})"
        );
    }
    assert!(eval.acceleration_residual() < 1e-12);
    // The tree's M is singular, Nᵀ M N is not.
    let m_tree = eval.mass_matrix();
    assert!(m_tree[(1, 1)].abs() < 1e-15, "{}", m_tree[(1, 1)]);
    let reduced = eval.constrained_mass_matrix();
    assert!(reduced.clone_owned().cholesky().is_some());
}
