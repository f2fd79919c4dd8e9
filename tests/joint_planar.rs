//! The planar joint (`Joint::planar`, URDF's `planar`): tests that can fail.
//!
//! - analytic motion: a free planar body in uniform gravity (any normal,
//!   offset centre of mass, full inertia, gravity with a normal part): its
//!   mass centre accelerates at the in-plane part of g and its spin is
//!   constant, at random states and integrated over time (a parabola);
//! - conservation: in-plane momentum, the angular momentum about the normal
//!   and the energy of a planar body carrying a tilted pendulum;
//! - an exact equivalence with the prismatic-prismatic-revolute chain that
//!   has the same configuration, whose intermediate bodies carry mass;
//! - Pinocchio's `JointModelPlanar` (tests/data/planar_pinocchio.txt, by
//!   scripts/pinocchio/planar_reference.py): M and du/dt;
//! - partial velocities against finite differences along dq/dt, M symmetric
//!   positive definite, the mass-matrix path and ABA agreeing;
//! - constraints (assembly's retraction) and the linearization: a planar
//!   body pinned in its plane is a compound pendulum, `ω² = m g d / I_O`;
//! - labels, neutral state, build-time refusals.

mod common;

use common::Rng;
use kane::constraints::{BallClosure, ConstraintSet, ConstraintWorkspace};
use kane::linearize::Linearizer;
use kane::model::joint::plane_axes;
use kane::{
    Body, BodyId, BuildError, ForwardDynamics, Joint, Model, ModelBuilder, Parent, State,
    UniformGravity, Workspace,
};
use nalgebra::{
    DMatrix, Isometry3, Matrix2, Matrix3, Translation3, UnitQuaternion, Vector2, Vector3,
};

const G: [f64; 3] = [0.3, -9.81, 1.2];

fn body(name: &str, mass: f64, com: [f64; 3], i: [[f64; 3]; 3]) -> Body {
    Body::new(
        name,
        mass,
        Vector3::from(com),
        Matrix3::from_fn(|r, c| i[r][c]),
    )
    .unwrap()
}

fn placement(axis: [f64; 3], angle: f64, t: [f64; 3]) -> Isometry3<f64> {
    let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_axis_angle(&axis, angle),
    )
}

fn gravity(b: &mut ModelBuilder, g: Vector3<f64>) {
    b.add_force(UniformGravity { acceleration: g });
}

/// du/dt by each forward-dynamics method; asserts that they agree.
fn udot_both(model: &Model, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let m = model.clone().with_forward_dynamics(method);
        let mut ws = Workspace::new(&m);
        let mut a = vec![0.0; m.nu()];
        m.udot(&mut ws, 0.0, q, u, &mut a).unwrap();
        out.push(a);
    }
    let scale = out[0].iter().fold(1.0f64, |s, x| s.max(x.abs()));
    let diff = out[0]
        .iter()
        .zip(&out[1])
        .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
    assert!(diff <= 1e-12 * scale, "mass-matrix path vs ABA: {diff:e}");
    out.swap_remove(0)
}

fn mass_matrix(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let mut ws = Workspace::new(model);
    model.mass_matrix(&mut ws, 0.0, q).unwrap().clone()
}

fn assert_spd(m: &DMatrix<f64>) {
    let scale = m.amax();
    assert!(
        (m - m.transpose()).amax() <= 1e-15 * scale,
        "M not symmetric"
    );
    let ev = m.clone().symmetric_eigenvalues();
    assert!(ev.min() > 1e-6 * scale, "M not positive definite: {ev}");
}

/// Classical RK4 on y = (q, u) with `steps` steps to `t_end`.
fn rk4(model: &Model, y0: &[f64], t_end: f64, steps: usize) -> Vec<f64> {
    let (nq, nu) = (model.nq(), model.nu());
    let mut ws = Workspace::new(model);
    let mut f = |y: &[f64]| {
        let (mut qd, mut ud) = (vec![0.0; nq], vec![0.0; nu]);
        model
            .state_derivative(&mut ws, 0.0, &y[..nq], &y[nq..], &mut qd, &mut ud)
            .unwrap();
        qd.extend(ud);
        qd
    };
    let h = t_end / steps as f64;
    let mut y = y0.to_vec();
    let add = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        y.iter().zip(k).map(|(a, b)| a + s * b).collect()
    };
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, h / 2.0));
        let k3 = f(&add(&y, &k2, h / 2.0));
        let k4 = f(&add(&y, &k3, h));
        for i in 0..y.len() {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    y
}

fn rot2(t: f64) -> Matrix2<f64> {
    let (s, c) = t.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// J = rot2(π/2): J v turns v by a quarter turn.
fn quarter(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// A free planar body to the ground, with the normal `n` and a rotated
/// parent placement: (model, world in-plane axes E1 E2, com offset along the
/// child-side in-plane axes).
fn free_planar_body(n: Vector3<f64>, g: Vector3<f64>) -> (Model, [Vector3<f64>; 2], Vector2<f64>) {
    let p = placement([0.3, -0.2, 1.0], 0.4, [0.2, -0.1, 0.3]);
    let com = [0.13, -0.07, 0.05];
    let puck = body(
        "puck",
        2.0,
        com,
        [
            [0.05, 0.004, -0.002],
            [0.004, 0.07, 0.003],
            [-0.002, 0.003, 0.09],
        ],
    );
    let mut b = ModelBuilder::new();
    b.add_body(
        puck,
        Parent::Ground,
        Joint::planar("table", n).with_parent_placement(p),
    )
    .unwrap();
    gravity(&mut b, g);
    let model = b.build().unwrap();
    let [e1, e2] = plane_axes(&n.normalize());
    let c = Vector3::from(com);
    (
        model,
        [p.rotation * e1, p.rotation * e2],
        Vector2::new(c.dot(&e1), c.dot(&e2)),
    )
}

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

/// A planar body (normal `n`) carrying a tilted pendulum: (model, puck, arm).
fn puck_with_pendulum(n: Vector3<f64>, g: Option<Vector3<f64>>) -> (Model, BodyId, BodyId) {
    let mut b = ModelBuilder::new();
    let puck = b
        .add_body(
            body(
                "puck",
                2.0,
                [0.1, -0.05, 0.02],
                [
                    [0.05, 0.004, -0.002],
                    [0.004, 0.07, 0.003],
                    [-0.002, 0.003, 0.09],
                ],
            ),
            Parent::Ground,
            Joint::planar("table", n).with_parent_placement(placement(
                [1.0, 0.2, 0.0],
                0.3,
                [0.0, 0.0, 0.5],
            )),
        )
        .unwrap();
    let arm = b
        .add_body(
            body(
                "arm",
                0.7,
                [0.15, 0.0, 0.01],
                [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]],
            ),
            puck,
            Joint::revolute("hinge", Vector3::new(0.2, 1.0, 0.3))
                .with_parent_placement(Isometry3::translation(0.3, 0.1, 0.05)),
        )
        .unwrap();
    if let Some(g) = g {
        gravity(&mut b, g);
    }
    (b.build().unwrap(), puck, arm)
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

/// Pinocchio's two models (see scripts/pinocchio/planar_reference.py).
fn pinocchio_model(name: &str) -> Model {
    let puck = body(
        "puck",
        2.0,
        [0.1, -0.05, 0.02],
        [
            [0.05, 0.004, -0.002],
            [0.004, 0.07, 0.003],
            [-0.002, 0.003, 0.09],
        ],
    );
    let arm = body(
        "arm",
        0.7,
        [0.15, 0.0, 0.01],
        [[0.002, 0.0, 0.0003], [0.0, 0.02, 0.0], [0.0003, 0.0, 0.021]],
    );
    let link = body(
        "link",
        1.5,
        [0.2, 0.0, 0.0],
        [[0.01, 0.0, 0.0], [0.0, 0.03, 0.001], [0.0, 0.001, 0.03]],
    );
    let slider = body(
        "slider",
        0.8,
        [0.05, 0.03, -0.02],
        [
            [0.006, 0.001, 0.0],
            [0.001, 0.008, -0.0005],
            [0.0, -0.0005, 0.01],
        ],
    );
    let mut b = ModelBuilder::new();
    if name == "planar_root" {
        let p = b
            .add_body(
                puck,
                Parent::Ground,
                Joint::planar("table", Vector3::z()).with_parent_placement(placement(
                    [0.3, -0.2, 1.0],
                    0.4,
                    [0.2, -0.1, 0.3],
                )),
            )
            .unwrap();
        b.add_body(
            arm,
            p,
            Joint::revolute("hinge", Vector3::new(0.2, 1.0, 0.3))
                .with_parent_placement(Isometry3::translation(0.3, 0.1, 0.05)),
        )
        .unwrap();
    } else {
        let l = b
            .add_body(
                link,
                Parent::Ground,
                Joint::revolute("shoulder", Vector3::y()),
            )
            .unwrap();
        b.add_body(
            slider,
            l,
            Joint::planar("table", Vector3::z()).with_parent_placement(placement(
                [1.0, 0.5, 0.0],
                0.7,
                [0.4, 0.0, 0.1],
            )),
        )
        .unwrap();
    }
    gravity(&mut b, Vector3::from(G));
    b.build().unwrap()
}

#[test]
fn mass_matrix_and_udot_match_pinocchio_joint_model_planar() {
    let text = include_str!("data/planar_pinocchio.txt");
    let mut cases = 0;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    while let Some(head) = lines.next() {
        let name = head.split(';').nth(1).unwrap();
        let mut field = |tag: &str| -> Vec<f64> {
            let l = lines.next().unwrap();
            let mut it = l.split(';');
            assert_eq!(it.next(), Some(tag));
            it.map(|x| x.parse().unwrap()).collect()
        };
        let (q, u, udot, m) = (field("q"), field("u"), field("udot"), field("M"));
        assert_eq!(lines.next(), Some("end"));
        let model = pinocchio_model(name);
        let got = udot_both(&model, &q, &u);
        let scale = udot.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let err = got
            .iter()
            .zip(&udot)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
        eprintln!("Pinocchio {name}: du/dt {:e} (relative)", err / scale);
        assert!(
            err < 1e-12 * scale,
            "{name}: du/dt {got:?} vs {udot:?}: {err:e}"
        );
        let mm = mass_matrix(&model, &q);
        let want = DMatrix::from_row_slice(4, 4, &m);
        let err = (&mm - &want).amax();
        eprintln!("Pinocchio {name}: M {:e} (relative)", err / want.amax());
        assert!(err < 1e-13 * want.amax(), "{name}: M {err:e}\n{mm}{want}");
        assert_spd(&mm);
        cases += 1;
    }
    assert_eq!(cases, 6);
}

#[test]
fn partial_velocities_are_the_derivatives_of_the_positions_along_dq_dt() {
    // v_k = Σ_r v_r^k u_r and ω_k = Σ_r ω_r^k u_r against central differences
    // of the mass centres and rotations along q ± h dq/dt(q, u).
    let mut rng = Rng(3);
    for name in ["planar_root", "planar_on_arm"] {
        let model = pinocchio_model(name);
        let q: Vec<f64> = (0..4).map(|_| rng.range(-1.0, 1.0)).collect();
        let u: Vec<f64> = (0..4).map(|_| rng.range(-1.5, 1.5)).collect();
        let mut qd = vec![0.0; 4];
        model.qdot(&q, &u, &mut qd).unwrap();
        let h = 1e-6;
        let at = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * b).collect() };
        let (qp, qm) = (at(h), at(-h));
        let zeros = [0.0; 4];
        let (mut w0, mut wp, mut wm) = (
            Workspace::new(&model),
            Workspace::new(&model),
            Workspace::new(&model),
        );
        let kin = model.kinematics(&mut w0, 0.0, &q, &u).unwrap();
        let kp = model.kinematics(&mut wp, 0.0, &qp, &zeros).unwrap();
        let km = model.kinematics(&mut wm, 0.0, &qm, &zeros).unwrap();
        for id in model.body_ids() {
            let fd_v =
                (kp.center_of_mass(id).unwrap() - km.center_of_mass(id).unwrap()) / (2.0 * h);
            let fd_r =
                (kp.rotation(id).unwrap().matrix() - km.rotation(id).unwrap().matrix()) / (2.0 * h);
            let w_skew = fd_r * kin.rotation(id).unwrap().matrix().transpose();
            let fd_w = Vector3::new(w_skew[(2, 1)], w_skew[(0, 2)], w_skew[(1, 0)]);
            let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
            for (r, ur) in u.iter().enumerate() {
                v += kin.partial_velocity(id, r).unwrap() * *ur;
                w += kin.partial_angular_velocity(id, r).unwrap() * *ur;
            }
            assert!((v - kin.velocity(id).unwrap()).norm() < 1e-14 * 10.0);
            eprintln!(
                "{name}: partials vs differences: v {:e}, ω {:e}",
                (v - fd_v).norm(),
                (w - fd_w).norm()
            );
            assert!((v - fd_v).norm() < 1e-8, "{name} {id:?}: v {v} vs {fd_v}");
            assert!((w - fd_w).norm() < 1e-8, "{name} {id:?}: ω {w} vs {fd_w}");
        }
    }
}

/// A planar body (normal z) in gravity −y, its point `pin` held at the
/// ground origin by an in-plane ball closure: a compound pendulum.
fn pinned_puck() -> (Model, ConstraintSet, f64) {
    let (m, d) = (2.0, 0.4);
    let i_zz = 0.09;
    let puck = body(
        "puck",
        m,
        [d, 0.0, 0.0],
        [[0.05, 0.0, 0.0], [0.0, 0.07, 0.0], [0.0, 0.0, i_zz]],
    );
    let mut b = ModelBuilder::new();
    let p = b
        .add_body(puck, Parent::Ground, Joint::planar("table", Vector3::z()))
        .unwrap();
    gravity(&mut b, Vector3::new(0.0, -9.81, 0.0));
    let model = b.build().unwrap();
    let pin =
        BallClosure::to_ground("pin", p, Vector3::zeros(), Vector3::zeros()).in_plane(Vector3::z());
    let set = ConstraintSet::new(&model, vec![Box::new(pin)]).unwrap();
    let omega = (m * 9.81 * d / (i_zz + m * d * d)).sqrt();
    (model, set, omega)
}

#[test]
fn a_pinned_planar_body_assembles_and_linearizes_to_a_compound_pendulum() {
    let (model, set, omega) = pinned_puck();
    // Assembly from a guess off the constraint: Newton through the planar
    // retraction must bring the origin back to the pin, keeping θ's role.
    let mut ws = ConstraintWorkspace::new(&model, &set).unwrap();
    let mut q = vec![0.05, -0.03, 0.6];
    let mut u = vec![0.2, -0.1, 0.5];
    let iterations = set
        .assemble(&model, &mut ws, 0.0, &mut q, &mut u, 1e-13)
        .unwrap();
    assert!(iterations >= 1);
    assert!(q[0].abs() < 1e-13 && q[1].abs() < 1e-13, "{q:?}");
    // The pinned origin has no velocity: the child-side speeds vanish.
    assert!(u[0].abs() < 1e-12 && u[1].abs() < 1e-12, "{u:?}");
    // Hanging: the body's x axis points down, θ = −π/2.
    let q0 = [0.0, 0.0, -std::f64::consts::FRAC_PI_2];
    let lm = Linearizer::new(&model, &set)
        .unwrap()
        .linearize(0.0, &q0, &[0.0; 3])
        .unwrap();
    let ev = lm.eigenvalues();
    let im = ev.iter().fold(0.0f64, |m, e| m.max(e.im));
    eprintln!(
        "pendulum frequency: {:e} (relative)",
        (im - omega).abs() / omega
    );
    assert!((im - omega).abs() < 1e-9 * omega, "{ev:?} vs ω = {omega}");
    assert!(ev.iter().all(|e| e.re.abs() < 1e-9), "{ev:?}");
}

#[test]
fn labels_neutral_state_and_refusals() {
    let (model, _, _) = puck_with_pendulum(Vector3::z(), None);
    let names: Vec<&str> = (0..model.nu())
        .map(|r| model.speed_name(r).unwrap())
        .collect();
    assert_eq!(
        names,
        ["table/vx", "table/vy", "table/wz", "hinge/angle_rate"]
    );
    assert_eq!(model.neutral_q(), vec![0.0; 4]);
    let id = model.joint_id("table").unwrap();
    let mut state = State::new(&model);
    state
        .set_planar_pose("table", Vector2::new(0.4, -0.2), 1.1)
        .unwrap()
        .set_planar_velocity(id, Vector2::new(0.3, 0.5), -0.7)
        .unwrap();
    assert_eq!(state.y(), &[0.4, -0.2, 1.1, 0.0, 0.3, 0.5, -0.7, 0.0]);
    assert_eq!(
        state.planar_velocity("table").unwrap(),
        (Vector2::new(0.3, 0.5), -0.7)
    );
    assert_eq!(
        state.planar_pose(id).unwrap(),
        (Vector2::new(0.4, -0.2), 1.1)
    );
    assert!(matches!(
        state.planar_pose("hinge"),
        Err(kane::EvalError::JointKindMismatch {
            kind: "revolute",
            ..
        })
    ));
    assert!(matches!(
        state.coordinate("table"),
        Err(kane::EvalError::JointKindMismatch { kind: "planar", .. })
    ));
    assert_eq!(
        (model.q_range(id).unwrap(), model.u_range(id).unwrap()),
        (0..3, 0..3)
    );

    let add = |joint: Joint, body: Body| {
        let mut b = ModelBuilder::new();
        b.add_body(body, Parent::Ground, joint)
            .map(|_| ())
            .and_then(|_| b.build().map(|_| ()))
    };
    let puck = || {
        body(
            "puck",
            1.0,
            [0.0; 3],
            [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
        )
    };
    assert!(matches!(
        add(Joint::planar("p", Vector3::zeros()), puck()),
        Err(BuildError::InvalidAxis { .. })
    ));
    assert!(matches!(
        add(
            Joint::planar("p", Vector3::z()).prescribed(kane::motion::Sinusoid::new(0.1, 1.0)),
            puck()
        ),
        Err(BuildError::PrescribedMultiDof { .. })
    ));
    // A point mass off the joint origin has no inertia about its own
    // normal line: the spin moves nothing.
    let point = Body::point_mass("dot", 1.0)
        .unwrap()
        .with_center_of_mass(Vector3::x())
        .unwrap();
    assert!(matches!(
        add(Joint::planar("p", Vector3::z()), point),
        Err(BuildError::SingularJointInertia { .. })
    ));
    // A rod along the normal: the same.
    let rod = Body::slender_rod("rod", 1.0, 1.0, Vector3::z()).unwrap();
    assert!(matches!(
        add(Joint::planar("p", Vector3::z()), rod),
        Err(BuildError::SingularJointInertia { .. })
    ));
    // A rod in the plane spins about its normal: accepted.
    let rod = Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap();
    assert!(add(Joint::planar("p", Vector3::z()), rod).is_ok());
}
