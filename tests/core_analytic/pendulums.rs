//! Simple and double pendulums against their closed forms.

use super::*;

// ----- simple pendulum -----------------------------------------------------------

/// A pendulum on a revolute joint about z, hanging along −y at q = 0, with
/// gravity along −y: the bob at (l sin q, −l cos q) has potential
/// V = −m g l cos q, so m l² q̈ = −m g l sin q. The whole pendulum can be
/// placed by a rigid `placement` of its joint frame (the equation is the same
/// if gravity is rotated with it).
fn pendulum(body: Body, g: f64, placement: Isometry3<f64>) -> Model {
    let mut b = ModelBuilder::new();
    b.add_body(
        body,
        Parent::Ground,
        Joint::revolute("pivot", Vector3::z()).with_parent_placement(placement),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: placement.rotation * Vector3::new(0.0, -g, 0.0),
    });
    b.build().unwrap()
}

fn check_pendulum(model: &Model, coefficient: f64, seed: u64) -> f64 {
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let mut worst: f64 = 0.0;
    let mut angles: Vec<f64> = vec![0.0, PI / 2.0, -PI / 2.0, PI, 3.0, -2.0];
    angles.extend((0..300).map(|_| rng.range(-2.0 * PI, 2.0 * PI)));
    for q in angles {
        let u = rng.range(-5.0, 5.0);
        let ud = udot_of(model, &mut ws, rng.range(0.0, 10.0), &[q], &[u]);
        let want = -coefficient * q.sin();
        let d = (ud[0] - want).abs();
        worst = worst.max(d);
        // ud is O(coefficient) ~ 20 s^-2 and comes from a handful of
        // roundings (axis-angle rotation, one cross product, m l² division):
        // ~1e-15 relative, 2e-14 absolute. 1e-13 is ~5 times that; a wrong
        // lever arm or inertia would be off by a fraction of the value.
        assert!(d < 1e-13, "q = {q}: du/dt = {}, expected {want}", ud[0]);
    }
    worst
}

#[test]
fn simple_pendulum_point_mass() {
    let (m, l, g) = (2.3, 0.7, 9.81);
    let bob = Body::point_mass("bob", m)
        .unwrap()
        .with_center_of_mass(Vector3::new(0.0, -l, 0.0))
        .unwrap();
    let model = pendulum(bob.clone(), g, Isometry3::identity());
    let w1 = check_pendulum(&model, g / l, 1);
    // The same pendulum with its pivot placed elsewhere and its joint frame
    // tilted (gravity tilted with it): identical dynamics.
    let placement = Isometry3::new(Vector3::new(0.4, -1.0, 2.5), Vector3::new(0.3, -0.7, 1.1));
    let model = pendulum(bob, g, placement);
    let w2 = check_pendulum(&model, g / l, 2);
    println!("point-mass pendulum: worst |du/dt + (g/l) sin q| = {w1:e} (placed: {w2:e})");
}

#[test]
fn simple_pendulum_distributed_rod() {
    // A uniform rod of length l hung from its end: I_pivot = m l²/3, gravity
    // moment −m g (l/2) sin q, so q̈ = −(3 g / 2 l) sin q.
    let (m, l, g) = (1.7, 1.3, 9.81);
    let rod = Body::slender_rod("rod", m, l, Vector3::y())
        .unwrap()
        .with_center_of_mass(Vector3::new(0.0, -l / 2.0, 0.0))
        .unwrap();
    let model = pendulum(rod, g, Isometry3::identity());
    let w = check_pendulum(&model, 1.5 * g / l, 3);
    println!("rod pendulum: worst |du/dt + (3g/2l) sin q| = {w:e}");
}

// ----- double pendulum -------------------------------------------------------------

/// Planar double pendulum of point masses (myphysicslab.com "Double
/// Pendulum", any Lagrangian mechanics text), absolute angles θ1, θ2 from
/// the downward vertical, Δ = θ1 − θ2, D = 2 m1 + m2 − m2 cos 2Δ:
///
/// θ1'' = [−g (2 m1 + m2) sin θ1 − m2 g sin(θ1 − 2 θ2)
///         − 2 sin Δ m2 (θ2'² L2 + θ1'² L1 cos Δ)] / (L1 D)
/// θ2'' = [2 sin Δ (θ1'² L1 (m1 + m2) + g (m1 + m2) cos θ1
///         + θ2'² L2 m2 cos Δ)] / (L2 D)
fn double_pendulum_closed_form(
    (m1, m2, l1, l2, g): (f64, f64, f64, f64, f64),
    th1: f64,
    th2: f64,
    w1: f64,
    w2: f64,
) -> (f64, f64) {
    let d = th1 - th2;
    let den = 2.0 * m1 + m2 - m2 * (2.0 * d).cos();
    let a1 = (-g * (2.0 * m1 + m2) * th1.sin()
        - m2 * g * (th1 - 2.0 * th2).sin()
        - 2.0 * d.sin() * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * d.cos()))
        / (l1 * den);
    let a2 = (2.0
        * d.sin()
        * (w1 * w1 * l1 * (m1 + m2) + g * (m1 + m2) * th1.cos() + w2 * w2 * l2 * m2 * d.cos()))
        / (l2 * den);
    (a1, a2)
}

#[test]
fn double_pendulum_matches_the_closed_form() {
    let p @ (m1, m2, l1, l2, g) = (1.3, 0.8, 1.1, 0.6, 9.81);
    let mut b = ModelBuilder::new();
    let upper = b
        .add_body(
            Body::point_mass("m1", m1)
                .unwrap()
                .with_center_of_mass(Vector3::new(0.0, -l1, 0.0))
                .unwrap(),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z()),
        )
        .unwrap();
    b.add_body(
        Body::point_mass("m2", m2)
            .unwrap()
            .with_center_of_mass(Vector3::new(0.0, -l2, 0.0))
            .unwrap(),
        upper,
        Joint::revolute("elbow", Vector3::z())
            .with_parent_placement(Isometry3::translation(0.0, -l1, 0.0)),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -g, 0.0),
    });
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(11);
    let (mut worst_a, mut worst_m): (f64, f64) = (0.0, 0.0);
    for _ in 0..500 {
        // Joint coordinates are relative: θ1 = q1, θ2 = q1 + q2.
        let q = [rng.range(-PI, PI), rng.range(-PI, PI)];
        let u = [rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)];
        let (a1, a2) = double_pendulum_closed_form(p, q[0], q[0] + q[1], u[0], u[0] + u[1]);
        let want = [a1, a2 - a1];
        let dynamics = model.dynamics(&mut ws, 0.0, &q, &u).unwrap();
        let got = dynamics.udot();
        let d = max_abs_diff(got, &want);
        worst_a = worst_a.max(d);
        // |θ''| <= ~60 s^-2 here (u up to 6 rad/s on θ2); D >= 2 m1 keeps
        // the closed form well conditioned, so both sides carry ~1e-15
        // relative round-off: 1e-13 absolute, with margin, against an O(1)
        // effect of any wrong term.
        assert!(
            d < 1e-12,
            "q {q:?} u {u:?}: du/dt {got:?}, closed form {want:?}"
        );
        // Mass matrix in relative coordinates, from
        // T = ½(m1+m2) L1² u1² + ½ m2 L2² (u1+u2)² + m2 L1 L2 u1 (u1+u2) cos q2.
        let c2 = q[1].cos();
        let m_want = DMatrix::from_row_slice(
            2,
            2,
            &[
                (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2,
                m2 * l2 * l2 + m2 * l1 * l2 * c2,
                m2 * l2 * l2 + m2 * l1 * l2 * c2,
                m2 * l2 * l2,
            ],
        );
        let mm = dynamics.mass_matrix();
        worst_m = worst_m.max((mm - &m_want).amax());
        // Entries O(3) kg m², a few roundings each.
        assert_relative_eq!(*mm, m_want, epsilon = 1e-14);
        assert_eq!(mm[(0, 1)], mm[(1, 0)], "mass matrix not symmetric");
        // det M = m2 L1² L2² (m1 + m2 sin² q2) > 0 and M11 > 0: positive definite.
        let det = mm[(0, 0)] * mm[(1, 1)] - mm[(0, 1)] * mm[(1, 0)];
        let det_want = m2 * l1 * l1 * l2 * l2 * (m1 + m2 * q[1].sin().powi(2));
        assert_relative_eq!(det, det_want, max_relative = 1e-13);
        assert!(mm[(0, 0)] > 0.0 && det > 0.0);
    }
    println!(
        "double pendulum: worst |du/dt - closed form| = {worst_a:e}, worst |M - M_analytic| = {worst_m:e}"
    );
}
