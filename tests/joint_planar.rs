//! The planar joint (`Joint::planar`, URDF's `planar`): its motion.
//!
//! - analytic motion: a free planar body in uniform gravity (any normal,
//!   offset centre of mass, full inertia, gravity with a normal part): its
//!   mass centre accelerates at the in-plane part of g and its spin is
//!   constant, at random states and integrated over time (a parabola);
//! - conservation: in-plane momentum, the angular momentum about the normal
//!   and the energy of a planar body carrying a tilted pendulum;
//! - an exact equivalence with the prismatic-prismatic-revolute chain that
//!   has the same configuration, whose intermediate bodies carry mass.
//!
//! Pinocchio, partial velocities, constraints, linearization and labels:
//! tests/joint_planar_reference.rs. Both check that the mass-matrix path and
//! ABA agree, and that M is symmetric positive definite.

mod common;
mod planar;

use common::Rng;
use kane::{Joint, ModelBuilder, Parent, Workspace};
use nalgebra::{DMatrix, Isometry3, Vector2, Vector3};
use planar::*;

#[test]
fn a_free_planar_body_falls_with_the_in_plane_gravity_and_spins_at_a_constant_rate() {
    // The joint's reactions are a force along n and moments about in-plane
    // axes: the mass centre accelerates at g's in-plane part g_p, the spin
    // about n is constant. With p the child-side origin, com = p + R(θ) c:
    // p̈ = g_p + ω² R(θ) c, and u_v = R(θ)ᵀ ṗ gives
    // du_v/dt = R(θ)ᵀ g_p + ω² c − ω J u_v,  dω/dt = 0.
    let g = Vector3::from(G);
    let mut rng = Rng(7);
    for n in [
        Vector3::z(),
        Vector3::new(0.3, -0.5, 0.8),
        Vector3::new(0.2, 0.4, -0.9),
        Vector3::x(),
    ] {
        let (model, [e1, e2], c) = free_planar_body(n, g);
        let g_p = Vector2::new(g.dot(&e1), g.dot(&e2));
        let mut worst = 0.0f64;
        for _ in 0..5 {
            let q: Vec<f64> = vec![
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-3.0, 3.0),
            ];
            let u: Vec<f64> = (0..3).map(|_| rng.range(-2.0, 2.0)).collect();
            let got = udot_both(&model, &q, &u);
            let (uv, w) = (Vector2::new(u[0], u[1]), u[2]);
            let want = rot2(q[2]).transpose() * g_p + c * (w * w) - quarter(&uv) * w;
            let err = (Vector2::new(got[0], got[1]) - want)
                .amax()
                .max(got[2].abs());
            worst = worst.max(err);
            assert!(err < 1e-13 * 10.0, "n = {n}: {got:?} vs {want}");
            assert_spd(&mass_matrix(&model, &q));
        }
        eprintln!("analytic du/dt, n = {:?}: {worst:e}", n.as_slice());
    }
}

#[test]
fn a_free_planar_body_traces_a_parabola_at_constant_spin() {
    // Normal z, identity placements: the mass centre at (x, y) + R(θ) c
    // moves on com0 + v0 t + ½ g_p t², θ = θ0 + ω t.
    let g = Vector3::from(G);
    let c = Vector2::new(0.13, -0.07);
    let puck = body(
        "puck",
        2.0,
        [c.x, c.y, 0.05],
        [[0.05, 0.0, 0.01], [0.0, 0.07, 0.0], [0.01, 0.0, 0.09]],
    );
    let mut b = ModelBuilder::new();
    b.add_body(puck, Parent::Ground, Joint::planar("table", Vector3::z()))
        .unwrap();
    gravity(&mut b, g);
    let model = b.build().unwrap();
    let (q0, u0) = ([0.4, -0.3, 0.8], [1.1, -0.6, 2.3]);
    let (p0, w) = (Vector2::new(q0[0], q0[1]), u0[2]);
    let r0 = rot2(q0[2]);
    let com0 = p0 + r0 * c;
    // d/dt (R c) = ω R J c; the origin's velocity R u_v.
    let v0 = r0 * Vector2::new(u0[0], u0[1]) + r0 * quarter(&c) * w;
    let t = 1.5;
    let y = rk4(&model, &[q0.as_slice(), u0.as_slice()].concat(), t, 3000);
    let theta = q0[2] + w * t;
    let com = com0 + v0 * t + Vector2::new(g.x, g.y) * (0.5 * t * t);
    let p = com - rot2(theta) * c;
    let err = [(y[0] - p.x), (y[1] - p.y), (y[2] - theta), (y[5] - w)]
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    eprintln!("parabola at t = {t}: {err:e}");
    assert!(err < 1e-10, "{y:?}: p {p}, θ {theta}: {err:e}");
}

#[test]
fn a_planar_body_with_a_pendulum_conserves_in_plane_momentum_and_energy() {
    let n = Vector3::new(0.1, 0.3, 1.0);
    let (model, _, _) = puck_with_pendulum(n, None);
    let (q0, u0) = ([0.2, -0.4, 0.7, 0.3], [0.8, -0.5, 1.7, -2.1]);
    let y0 = [q0.as_slice(), u0.as_slice()].concat();
    let measure = |y: &[f64]| {
        let mut ws = Workspace::new(&model);
        let kin = model.kinematics(&mut ws, 0.0, &y[..4], &y[4..]).unwrap();
        // The world normal: the parent placement turns the joint frame.
        let nw = placement([1.0, 0.2, 0.0], 0.3, [0.0; 3]).rotation * n.normalize();
        let p = kin.linear_momentum();
        (
            p - nw * p.dot(&nw),
            kin.angular_momentum_about(&Vector3::zeros()).dot(&nw),
            kin.kinetic_energy(),
        )
    };
    let (p0, h0, t0) = measure(&y0);
    let y = rk4(&model, &y0, 2.0, 4000);
    let (p1, h1, t1) = measure(&y);
    assert!(
        p0.norm() > 0.5 && h0.abs() > 0.1,
        "a trivial case: {p0} {h0}"
    );
    eprintln!(
        "drifts over 2 s: in-plane P {:e}, H·n {:e}, T {:e} (relative)",
        (p1 - p0).norm() / p0.norm(),
        (h1 - h0).abs() / h0.abs(),
        (t1 - t0).abs() / t0
    );
    assert!((p1 - p0).norm() < 1e-9 * p0.norm(), "{p0} -> {p1}");
    assert!((h1 - h0).abs() < 1e-9 * h0.abs(), "{h0} -> {h1}");
    assert!((t1 - t0).abs() < 1e-9 * t0, "{t0} -> {t1}");
    // In gravity: the energy.
    let (model, _, _) = puck_with_pendulum(n, Some(Vector3::from(G)));
    let energy = |y: &[f64]| {
        let mut ws = Workspace::new(&model);
        let kin = model.kinematics(&mut ws, 0.0, &y[..4], &y[4..]).unwrap();
        kin.total_energy().unwrap()
    };
    let e0 = energy(&y0);
    let e1 = energy(&rk4(&model, &y0, 2.0, 4000));
    eprintln!(
        "energy drift in gravity over 2 s: {:e}",
        (e1 - e0).abs() / e0.abs().max(1.0)
    );
    assert!((e1 - e0).abs() < 1e-9 * e0.abs().max(1.0), "{e0} -> {e1}");
}

#[test]
fn the_planar_joint_is_the_prismatic_prismatic_revolute_chain() {
    // Chain A: P(x) -> b1 (m1) -> P(y) -> b2 (m2) -> R(z) -> the puck, and
    // the puck's pendulum. Model B: the puck on a planar joint, the same
    // pendulum. Same q = (x, y, θ, φ); u_A = (ẋ, ẏ, ω, φ̇), u_B = T u_A with
    // T = diag(R(θ)ᵀ, 1, 1). b1 and b2 translate without turning: their
    // kinetic energy is ½ u_Aᵀ D u_A, D = diag(m1 + m2, m2, 0, 0), and
    // gravity acts on them with d_g = ((m1 + m2) g_x, m2 g_y, 0, 0). Kane's
    // equations of A are those of B mapped by Tᵀ plus these terms:
    //   M_A = Tᵀ M_B T + D,
    //   (Tᵀ M_B T + D) du_A/dt = Tᵀ M_B (du_B/dt|_B − dT/dt u_A) + d_g,
    // du_B/dt|_B being model B's own du/dt at (q, T u_A), and
    // dT/dt u_A = (ω v_y, −ω v_x, 0, 0) with (v_x, v_y) = R(θ)ᵀ (ẋ, ẏ).
    let g = Vector3::from(G);
    let (m1, m2) = (0.9, 0.6);
    let puck = || {
        body(
            "puck",
            2.0,
            [0.1, -0.05, 0.02],
            [
                [0.05, 0.004, -0.002],
                [0.004, 0.07, 0.003],
                [-0.002, 0.003, 0.09],
            ],
        )
    };
    let arm = || {
        body(
            "arm",
            0.7,
            [0.15, 0.0, 0.01],
            [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]],
        )
    };
    let hinge = || {
        Joint::revolute("hinge", Vector3::new(0.2, 1.0, 0.3))
            .with_parent_placement(Isometry3::translation(0.3, 0.1, 0.05))
    };
    let mut a = ModelBuilder::new();
    let b1 = a
        .add_body(
            body(
                "b1",
                m1,
                [0.2, 0.1, -0.3],
                [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.02]],
            ),
            Parent::Ground,
            Joint::prismatic("x", Vector3::x()),
        )
        .unwrap();
    let b2 = a
        .add_body(
            body(
                "b2",
                m2,
                [-0.1, 0.3, 0.2],
                [[0.02, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.02]],
            ),
            b1,
            Joint::prismatic("y", Vector3::y()),
        )
        .unwrap();
    let p = a
        .add_body(puck(), b2, Joint::revolute("spin", Vector3::z()))
        .unwrap();
    a.add_body(arm(), p, hinge()).unwrap();
    gravity(&mut a, g);
    let chain = a.build().unwrap();
    let mut b = ModelBuilder::new();
    let p = b
        .add_body(puck(), Parent::Ground, Joint::planar("table", Vector3::z()))
        .unwrap();
    b.add_body(arm(), p, hinge()).unwrap();
    gravity(&mut b, g);
    let planar = b.build().unwrap();

    let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![m1 + m2, m2, 0.0, 0.0]));
    let d_g = nalgebra::DVector::from_vec(vec![(m1 + m2) * g.x, m2 * g.y, 0.0, 0.0]);
    let mut rng = Rng(11);
    for _ in 0..6 {
        let q: Vec<f64> = vec![
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-3.0, 3.0),
            rng.range(-2.0, 2.0),
        ];
        let u_a: Vec<f64> = (0..4).map(|_| rng.range(-2.0, 2.0)).collect();
        let mut t = DMatrix::identity(4, 4);
        t.view_mut((0, 0), (2, 2))
            .copy_from(&rot2(q[2]).transpose());
        let u_b: Vec<f64> = (&t * nalgebra::DVector::from_column_slice(&u_a))
            .iter()
            .copied()
            .collect();

        let (m_a, m_b) = (mass_matrix(&chain, &q), mass_matrix(&planar, &q));
        assert_spd(&m_b);
        let want = t.transpose() * &m_b * &t + &d;
        let err = (&m_a - &want).amax();
        eprintln!("chain M: {:e} (relative)", err / m_a.amax());
        assert!(err < 1e-14 * m_a.amax() * 10.0, "M: {err:e}\n{m_a}{want}");

        let got = udot_both(&chain, &q, &u_a);
        let udot_b = udot_both(&planar, &q, &u_b);
        let w = u_a[2];
        let tdot_u = nalgebra::DVector::from_vec(vec![w * u_b[1], -w * u_b[0], 0.0, 0.0]);
        let rhs = t.transpose() * &m_b * (nalgebra::DVector::from_vec(udot_b) - tdot_u) + &d_g;
        let want = (t.transpose() * &m_b * &t + &d).lu().solve(&rhs).unwrap();
        let scale = want.amax().max(1.0);
        let err = got
            .iter()
            .zip(want.iter())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        eprintln!("chain du/dt: {:e} (relative)", err / scale);
        assert!(err < 1e-12 * scale, "du/dt: {got:?} vs {want}: {err:e}");
    }
}
