//! Analytic verification of the Kane core: closed-form solutions and
//! identities that hold exactly (to round-off), derived by hand in the
//! comments, never from the code under test.
//!
//! Conventions used throughout (see `JointKind`): a free joint to the ground
//! has q = (x, y, z, qw, qx, qy, qz) and u = (velocity of the body origin, E
//! components; angular velocity, body components); a spherical joint has the
//! quaternion in q and the relative angular velocity in child components in
//! u; revolute q = angle, u = rate.

use approx::assert_relative_eq;
use kane::models::space_robot::{SpaceRobot, SpaceRobotParams};
use kane::motion::{Polynomial, Sinusoid, Sum};
use kane::{
    Body, BodyId, BodyLoad, Joint, JointKind, Model, ModelBuilder, Parent, UniformGravity,
    Workspace,
};
use nalgebra::{DMatrix, Isometry3, Matrix3, Point3, Quaternion, UnitQuaternion, Vector3};
use std::f64::consts::PI;
use std::sync::Arc;

// ----- helpers -----------------------------------------------------------------

mod common;
use common::Rng;

fn quat_q(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = q.quaternion();
    [c.w, c.i, c.j, c.k]
}

/// A random state of any model: random positions within ±1 m, angles in
/// ±π, random unit quaternions, speeds in ±`speed`.
fn random_state(model: &Model, rng: &mut Rng, speed: f64) -> (Vec<f64>, Vec<f64>) {
    let mut q = model.neutral_q();
    for id in model.body_ids() {
        let range = model.q_range(id).unwrap();
        if range.is_empty() {
            continue;
        }
        let s = range.start;
        match model.joint(id).unwrap().kind() {
            JointKind::Free => {
                for i in 0..3 {
                    q[s + i] = rng.range(-1.0, 1.0);
                }
                q[s + 3..s + 7].copy_from_slice(&quat_q(&rng.quaternion()));
            }
            JointKind::Spherical => q[s..s + 4].copy_from_slice(&quat_q(&rng.quaternion())),
            _ => q[s] = rng.range(-PI, PI),
        }
    }
    let u = (0..model.nu()).map(|_| rng.range(-speed, speed)).collect();
    (q, u)
}

fn udot_of(model: &Model, ws: &mut Workspace, t: f64, q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; model.nu()];
    model.udot(ws, t, q, u, &mut out).unwrap();
    out
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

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

// ----- torque-free rigid body -----------------------------------------------------------

fn free_body_model(body: Body, gravity: Option<Vector3<f64>>) -> Model {
    let mut b = ModelBuilder::new();
    b.add_body(body, Parent::Ground, Joint::free("float"))
        .unwrap();
    if let Some(g) = gravity {
        b.add_force(UniformGravity { acceleration: g });
    }
    b.build().unwrap()
}

/// Euler's equations about the mass centre, body components:
/// I dω/dt + ω × I ω = 0 (no moment about C; uniform gravity has none).
/// The mass centre accelerates with g (0 without gravity); the body origin O,
/// at −c from C (c = centre-of-mass offset, body frame), has
/// a_O = a_C − (α × c + ω × (ω × c)), which in E components is
/// g − R (α_b × c + ω_b × (ω_b × c)), α_b = dω_b/dt.
fn check_rigid_body(c: Vector3<f64>, gravity: Option<Vector3<f64>>, seed: u64) -> f64 {
    let mut rng = Rng(seed);
    let inertia = rng.inertia();
    let model = free_body_model(Body::new("body", 3.2, c, inertia).unwrap(), gravity);
    let mut ws = Workspace::new(&model);
    let g = gravity.unwrap_or_else(Vector3::zeros);
    let inv = inertia.try_inverse().unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let (q, u) = random_state(&model, &mut rng, 2.0);
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[4], q[5], q[6]));
        let w = Vector3::new(u[3], u[4], u[5]);
        let alpha = -(inv * w.cross(&(inertia * w)));
        let a_o = g - rot * (alpha.cross(&c) + w.cross(&w.cross(&c)));
        let want = [a_o.x, a_o.y, a_o.z, alpha.x, alpha.y, alpha.z];
        let got = udot_of(&model, &mut ws, 0.0, &q, &u);
        let d = max_abs_diff(&got, &want);
        worst = worst.max(d);
        // |ω| <= 3.5 rad/s, principal moments in [0.1, 1] kg m² (condition
        // <= 10): |α| <= ~100, and both sides are a 3x3 solve of O(10)
        // numbers: ~1e-14 absolute round-off; 1e-12 leaves margin (g adds
        // ~1e-15).
        assert!(
            d < 1e-12,
            "state q {q:?} u {u:?}: got {got:?}, Euler says {want:?}"
        );
    }
    worst
}

#[test]
fn torque_free_body_with_centre_of_mass_at_the_origin_follows_euler() {
    let w = check_rigid_body(Vector3::zeros(), None, 21);
    println!("torque-free body, c = 0: worst deviation {w:e}");
}

#[test]
fn torque_free_body_with_offset_centre_of_mass() {
    let w1 = check_rigid_body(Vector3::new(0.3, -0.25, 0.4), None, 22);
    // Same with uniform gravity: it adds g to a_C and nothing to α.
    let w2 = check_rigid_body(
        Vector3::new(-0.2, 0.5, 0.1),
        Some(Vector3::new(0.5, -1.0, -9.81)),
        23,
    );
    println!("offset c: worst deviation {w1:e}; with gravity {w2:e}");
}

// ----- spherical joint vs three revolutes -------------------------------------------------

#[test]
fn spherical_joint_equals_a_chain_of_three_revolutes() {
    // A heavy body C pivoting about the fixed point p0. Chain: revolute x
    // (body A), revolute y (body B), revolute z (body C), all three joints at
    // p0; A and B are point masses exactly at p0, which never moves, so they
    // have zero velocity and acceleration and contribute nothing to any
    // generalized force or inertia: the chain is exactly the body C on a ball
    // joint at p0, with orientation R = Rx(a) Ry(b) Rz(c).
    let mut rng = Rng(31);
    let p0 = Vector3::new(0.3, -0.2, 1.5);
    let m = 2.1;
    let c = Vector3::new(0.2, -0.1, -0.6);
    let i_c = rng.inertia();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let heavy = Body::new("C", m, c, i_c).unwrap();

    let mut b = ModelBuilder::new();
    let a_id = b
        .add_body(
            Body::point_mass("A", 0.7).unwrap(),
            Parent::Ground,
            Joint::revolute("rx", Vector3::x())
                .with_parent_placement(Isometry3::translation(p0.x, p0.y, p0.z)),
        )
        .unwrap();
    let b_id = b
        .add_body(
            Body::point_mass("B", 0.4).unwrap(),
            a_id,
            Joint::revolute("ry", Vector3::y()),
        )
        .unwrap();
    let c_chain = b
        .add_body(heavy.clone(), b_id, Joint::revolute("rz", Vector3::z()))
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    let chain = b.build().unwrap();

    let mut b = ModelBuilder::new();
    let c_ball = b
        .add_body(
            heavy,
            Parent::Ground,
            Joint::spherical("ball")
                .with_parent_placement(Isometry3::translation(p0.x, p0.y, p0.z)),
        )
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    let ball = b.build().unwrap();

    let (mut ws1, mut ws2) = (Workspace::new(&chain), Workspace::new(&ball));
    let (mut worst_models, mut worst_analytic): (f64, f64) = (0.0, 0.0);
    for _ in 0..300 {
        // Away from gimbal lock: |b| <= 1.2 rad (cos b >= 0.36).
        let (qa, qb, qc) = (rng.range(-PI, PI), rng.range(-1.2, 1.2), rng.range(-PI, PI));
        let (da, db, dc) = (
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
        );
        let rq = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), qa)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), qb)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), qc);
        // Body components of ω for R = Rx(a) Ry(b) Rz(c) (the seed's II.14):
        // ω_b = (a' cb cc + b' sc, −a' cb sc + b' cc, a' sb + c').
        let (sb, cb, sc, cc) = (qb.sin(), qb.cos(), qc.sin(), qc.cos());
        let wb = Vector3::new(
            da * cb * cc + db * sc,
            -da * cb * sc + db * cc,
            da * sb + dc,
        );
        let d1 = chain
            .dynamics(&mut ws1, 0.0, &[qa, qb, qc], &[da, db, dc])
            .unwrap();
        let (alpha1, acc1) = (
            d1.angular_acceleration(c_chain).unwrap(),
            d1.acceleration(c_chain).unwrap(),
        );
        let (w1, r1) = (
            d1.kinematics().angular_velocity(c_chain).unwrap(),
            d1.kinematics().rotation(c_chain).unwrap(),
        );
        let d2 = ball
            .dynamics(&mut ws2, 0.0, &quat_q(&rq), wb.as_slice())
            .unwrap();
        let (alpha2, acc2) = (
            d2.angular_acceleration(c_ball).unwrap(),
            d2.acceleration(c_ball).unwrap(),
        );
        let w2 = d2.kinematics().angular_velocity(c_ball).unwrap();
        let ud2 = Vector3::from_column_slice(d2.udot());
        // Same pose and angular velocity (kinematics sanity).
        let rot = *rq.to_rotation_matrix().matrix();
        assert_relative_eq!(*r1.matrix(), rot, epsilon = 1e-15);
        assert_relative_eq!(w1, rot * wb, epsilon = 1e-14);
        assert_relative_eq!(w2, rot * wb, epsilon = 1e-14);
        // Analytic: Euler about the fixed pivot O, E components:
        // I_O α + ω × I_O ω = r × m g, r = R c, I_O = R (I_c + m(|c|² 1 − c cᵀ)) Rᵀ;
        // a_C = α × r + ω × (ω × r).
        let r = rot * c;
        let i_o = rot
            * (i_c + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * m)
            * rot.transpose();
        let w = rot * wb;
        let alpha = i_o.try_inverse().unwrap() * (r.cross(&(g * m)) - w.cross(&(i_o * w)));
        let acc = alpha.cross(&r) + w.cross(&w.cross(&r));
        let dm = (alpha1 - alpha2).amax().max((acc1 - acc2).amax());
        let da_ = (alpha1 - alpha)
            .amax()
            .max((acc1 - acc).amax())
            .max((alpha2 - alpha).amax())
            .max((acc2 - acc).amax());
        worst_models = worst_models.max(dm);
        worst_analytic = worst_analytic.max(da_);
        // |α| up to ~50 rad/s² (gravity moment ~13 N m on ~1 kg m², ω² terms
        // ~10); the chain solves through a Jacobian of condition <= 1/cos² b
        // ~ 8: ~1e-14 relative error, ~1e-12 absolute at worst. 1e-11 bounds
        // round-off; any modelling difference is O(1).
        assert!(
            dm < 1e-11,
            "chain vs ball: α {alpha1:?} vs {alpha2:?}, a {acc1:?} vs {acc2:?}"
        );
        assert!(
            da_ < 1e-11,
            "vs Euler about the pivot: α {alpha1:?} / {alpha2:?} vs {alpha:?}, a {acc1:?} / {acc2:?} vs {acc:?}"
        );
        // The ball's du/dt is α in body components (dω_b/dt = Rᵀ α).
        assert!((ud2 - rot.transpose() * alpha).amax() < 1e-11);
    }
    println!(
        "spherical vs 3 revolutes: worst model difference {worst_models:e}, worst vs analytic {worst_analytic:e}"
    );
}

// ----- fixed joint = merged body --------------------------------------------------------------

#[test]
fn welded_pair_behaves_as_the_merged_body() {
    let mut rng = Rng(41);
    let a = Body::cuboid("A", 2.0, Vector3::new(0.6, 0.3, 0.2))
        .unwrap()
        .with_center_of_mass(Vector3::new(0.05, -0.02, 0.01))
        .unwrap();
    let bb = Body::solid_cylinder("B", 0.9, 0.1, 0.5, Vector3::new(0.3, 0.4, 0.866))
        .unwrap()
        .with_center_of_mass(Vector3::new(0.1, 0.05, -0.2))
        .unwrap();
    let parent_pl = Isometry3::new(Vector3::new(0.4, -0.1, 0.25), Vector3::new(0.3, -0.5, 0.8));
    let child_pl = Isometry3::new(Vector3::new(-0.05, 0.02, 0.1), Vector3::new(0.1, 0.2, -0.3));
    // B's frame in A's frame: X = parent_placement · child_placement.
    let pose = parent_pl * child_pl;
    let g = Vector3::new(0.3, -1.2, -9.81);
    let load_point = Vector3::new(0.2, -0.1, 0.3); // in B's frame
    let force = Vector3::new(1.5, -0.7, 2.0);
    let torque = Vector3::new(-0.3, 0.8, 0.25);

    let mut b = ModelBuilder::new();
    let a_id = b
        .add_body(a.clone(), Parent::Ground, Joint::free("float"))
        .unwrap();
    let b_id = b
        .add_body(
            bb.clone(),
            a_id,
            Joint::fixed("weld")
                .with_parent_placement(parent_pl)
                .with_child_placement(child_pl),
        )
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(b_id, load_point, force, torque));
    let pair = b.build().unwrap();
    assert_eq!((pair.nq(), pair.nu()), (7, 6));

    let merged_body = a.merged_with(&bb, &pose).unwrap();
    let mut b = ModelBuilder::new();
    let m_id = b
        .add_body(merged_body, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(
        m_id,
        // A point (not a vector): `Isometry * Point3` translates as well as rotates.
        (pose * Point3::from(load_point)).coords,
        force,
        torque,
    ));
    let merged = b.build().unwrap();

    let (mut ws1, mut ws2) = (Workspace::new(&pair), Workspace::new(&merged));
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let (q, u) = random_state(&pair, &mut rng, 3.0);
        let t = rng.range(0.0, 5.0);
        let u1 = udot_of(&pair, &mut ws1, t, &q, &u);
        let u2 = udot_of(&merged, &mut ws2, t, &q, &u);
        let d = max_abs_diff(&u1, &u2);
        worst = worst.max(d);
        // du/dt up to ~100 (|ω| ~ 5 rad/s on a body of small inertia);
        // two different summation orders of the same composite: ~1e-14
        // relative. 1e-11 absolute; a wrong weld pose is off by O(1).
        assert!(d < 1e-11, "welded pair {u1:?} vs merged body {u2:?}");
        let e1 = pair
            .kinematics(&mut ws1, t, &q, &u)
            .unwrap()
            .kinetic_energy();
        let e2 = merged
            .kinematics(&mut ws2, t, &q, &u)
            .unwrap()
            .kinetic_energy();
        assert_relative_eq!(e1, e2, max_relative = 1e-13);
    }
    println!("fixed weld vs merged body: worst |Δ du/dt| = {worst:e}");
}

// ----- momentum and energy ----------------------------------------------------------------------

/// A free-floating 4-body tree, no forces: base (free), slider on the base
/// (prismatic, prescribed), arm on the slider (revolute, prescribed), ball on
/// the base (spherical, free).
fn floating_tree() -> Model {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 4.0, Vector3::new(0.8, 0.5, 0.3))
                .unwrap()
                .with_center_of_mass(Vector3::new(0.05, 0.02, -0.03))
                .unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let slider = b
        .add_body(
            Body::cuboid("slider", 0.7, Vector3::new(0.2, 0.1, 0.1)).unwrap(),
            base,
            Joint::prismatic("slide", Vector3::new(1.0, 0.5, -0.2))
                .with_parent_placement(Isometry3::new(
                    Vector3::new(0.3, 0.1, 0.2),
                    Vector3::new(0.0, 0.4, 0.0),
                ))
                .prescribed(Sinusoid {
                    amplitude: 0.15,
                    angular_frequency: 2.0,
                    phase: 0.3,
                    offset: 0.05,
                }),
        )
        .unwrap();
    b.add_body(
        Body::slender_rod("arm", 0.5, 0.6, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.3, 0.0, 0.0))
            .unwrap(),
        slider,
        Joint::revolute("elbow", Vector3::new(0.2, 0.3, 1.0))
            .with_parent_placement(Isometry3::translation(0.1, 0.0, 0.05))
            .prescribed(Sum(vec![
                Arc::new(Sinusoid::new(0.8, 1.3)),
                Arc::new(Polynomial {
                    coefficients: vec![0.1, -0.2, 0.05],
                }),
            ])),
    )
    .unwrap();
    b.add_body(
        Body::new(
            "ball",
            1.1,
            Vector3::new(0.0, 0.15, -0.1),
            Matrix3::new(
                0.02, 0.003, -0.001, 0.003, 0.03, 0.002, -0.001, 0.002, 0.025,
            ),
        )
        .unwrap(),
        base,
        Joint::spherical("shoulder").with_parent_placement(Isometry3::new(
            Vector3::new(-0.35, 0.0, 0.1),
            Vector3::new(0.5, 0.0, -0.2),
        )),
    )
    .unwrap();
    b.build().unwrap()
}

struct Diag {
    p: Vector3<f64>,
    h: Vector3<f64>,
    t: f64,
}

fn diag(model: &Model, ws: &mut Workspace, t: f64, q: &[f64], u: &[f64]) -> Diag {
    let kin = model.kinematics(ws, t, q, u).unwrap();
    Diag {
        p: kin.linear_momentum(),
        h: kin.angular_momentum_about_center_of_mass(),
        t: kin.kinetic_energy(),
    }
}

/// Momentum and energy rates at random states of a model with no external
/// forces: dP/dt = 0, dH_C/dt = 0, dT/dt = drive power, checked both through
/// the dynamics' own rates and by central differences of the diagnostics
/// along the state derivative (t ± h, q ± h dq/dt, u ± h du/dt): the
/// derivative along the tangent of the trajectory is the time derivative.
/// A random state `(t, q, u)`.
type StateSampler<'a> = dyn FnMut(&mut Rng) -> (f64, Vec<f64>, Vec<f64>) + 'a;

fn check_momentum(model: &Model, seed: u64, states: &mut StateSampler<'_>) {
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let h = 1e-5;
    let (mut w_rate, mut w_fd, mut w_e, mut w_efd): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..100 {
        let (t, q, u) = states(&mut rng);
        let (p_rate, h_rate, t_rate, power, ud) = {
            let d = model.dynamics(&mut ws, t, &q, &u).unwrap();
            (
                d.linear_momentum_rate(),
                d.angular_momentum_rate_about_center_of_mass(),
                d.kinetic_energy_rate(),
                d.drive_power(),
                d.udot().to_vec(),
            )
        };
        let mut qd = vec![0.0; model.nq()];
        model.qdot(&q, &u, &mut qd).unwrap();
        let step = |s: f64| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + s * b).collect();
            let us: Vec<f64> = u.iter().zip(&ud).map(|(a, b)| a + s * b).collect();
            (t + s, qs, us)
        };
        let (tp, qp, up) = step(h);
        let (tm, qm, um) = step(-h);
        let dp = diag(model, &mut ws, tp, &qp, &up);
        let dm = diag(model, &mut ws, tm, &qm, &um);
        let fd_p = (dp.p - dm.p) / (2.0 * h);
        let fd_h = (dp.h - dm.h) / (2.0 * h);
        let fd_t = (dp.t - dm.t) / (2.0 * h);
        let rate = p_rate.amax().max(h_rate.amax());
        let fd = fd_p.amax().max(fd_h.amax());
        w_rate = w_rate.max(rate);
        w_fd = w_fd.max(fd);
        w_e = w_e.max((t_rate - power).abs());
        w_efd = w_efd.max((t_rate - fd_t).abs());
        // Rates: sums of m a and I α + ω × I ω of O(10) N terms that cancel:
        // ~1e-14 round-off; 1e-12. A missing term would leave O(1).
        assert!(rate < 1e-12, "dP/dt {p_rate:?}, dH/dt {h_rate:?}");
        // Finite differences: truncation h²/6 |x'''| with |x'''| <= ~1e3
        // along the straight tangent line (speeds ~3, rates ~10 s^-1):
        // ~2e-8; round-off eps |P, H| / h ~ 2e-16 * 20 / 1e-5 ~ 5e-10. 1e-7
        // bounds both; a non-conserving model would show O(1).
        assert!(
            fd < 1e-7,
            "finite differences: dP/dt {fd_p:?}, dH/dt {fd_h:?}"
        );
        // dT/dt = Σ τ dθ/dt (no external forces): both O(10) W, round-off
        // 1e-13; against the difference of T, the same 1e-7 budget as above.
        assert!(
            (t_rate - power).abs() < 1e-11,
            "dT/dt {t_rate} vs drive power {power}"
        );
        assert!(
            (t_rate - fd_t).abs() < 1e-7,
            "dT/dt {t_rate} vs finite difference {fd_t}"
        );
    }
    println!(
        "momentum rates: worst {w_rate:e}; finite-difference rates: worst {w_fd:e}; |dT/dt - power| {w_e:e}; |dT/dt - FD| {w_efd:e}"
    );
}

#[test]
fn space_robot_conserves_momentum_and_energy_balances_drive_power() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    check_momentum(model, 51, &mut |rng| {
        let t = rng.range(0.0, 300.0);
        let qu = rng.quaternion();
        let mut q = vec![
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
        ];
        q.extend(quat_q(&qu));
        let u = (0..6).map(|_| rng.range(-3.0, 3.0)).collect();
        (t, q, u)
    });
}

#[test]
fn floating_tree_conserves_momentum_and_energy_balances_drive_power() {
    let model = floating_tree();
    assert_eq!((model.nq(), model.nu()), (11, 9));
    let m2 = model.clone();
    check_momentum(&model, 52, &mut |rng| {
        let (q, u) = random_state(&m2, rng, 3.0);
        (rng.range(0.0, 20.0), q, u)
    });
}

#[test]
fn drive_power_is_nonzero_so_the_energy_check_has_teeth() {
    // Guard against a vacuous energy check: at a generic state the prescribed
    // joints do work (|dT/dt| well above the 1e-11 tolerance).
    let model = floating_tree();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(53);
    let (q, u) = random_state(&model, &mut rng, 3.0);
    let d = model.dynamics(&mut ws, 0.7, &q, &u).unwrap();
    assert!(
        d.drive_power().abs() > 1e-3,
        "drive power {}",
        d.drive_power()
    );
}

// ----- Kane's equations: mass matrix, F_r, F*_r ------------------------------------------------------

/// A mixed tree with gravity and a load: free base, free revolute and
/// prismatic joints, a spherical joint and a prescribed revolute.
fn mixed_tree() -> (
    Model,
    BodyId,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
    Vector3<f64>,
) {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 3.0, Vector3::new(0.5, 0.4, 0.3)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let link = b
        .add_body(
            Body::slender_rod("link", 0.8, 0.7, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.35, 0.0, 0.0))
                .unwrap(),
            base,
            Joint::revolute("hinge", Vector3::new(0.0, 0.3, 1.0))
                .with_parent_placement(Isometry3::translation(0.25, 0.0, 0.1)),
        )
        .unwrap();
    let slider = b
        .add_body(
            Body::sphere("slider", 0.4, 0.05).unwrap(),
            link,
            Joint::prismatic("rail", Vector3::x()).with_parent_placement(Isometry3::new(
                Vector3::new(0.2, 0.0, 0.0),
                Vector3::new(0.0, 0.0, 0.3),
            )),
        )
        .unwrap();
    b.add_body(
        Body::solid_cylinder("wheel", 0.6, 0.1, 0.04, Vector3::z()).unwrap(),
        slider,
        Joint::revolute("spin", Vector3::z()).prescribed(Sinusoid::new(1.0, 3.0)),
    )
    .unwrap();
    let ball = b
        .add_body(
            Body::cuboid("ball", 1.2, Vector3::new(0.1, 0.2, 0.3))
                .unwrap()
                .with_center_of_mass(Vector3::new(0.0, 0.0, -0.15))
                .unwrap(),
            base,
            Joint::spherical("neck")
                .with_parent_placement(Isometry3::translation(-0.25, 0.0, 0.15)),
        )
        .unwrap();
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (point, force, torque) = (
        Vector3::new(0.05, 0.1, -0.2),
        Vector3::new(2.0, -1.0, 0.5),
        Vector3::new(0.1, 0.3, -0.2),
    );
    b.add_force(UniformGravity { acceleration: g });
    b.add_force(BodyLoad::constant(ball, point, force, torque));
    (b.build().unwrap(), ball, g, point, force, torque)
}

#[test]
fn kane_equations_hold_and_mass_matrix_is_spd() {
    let (model, ball, g, point, force, torque) = mixed_tree();
    let nu = model.nu();
    assert_eq!(nu, 6 + 1 + 1 + 3);
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(61);
    let mut worst = [0.0f64; 6];
    for _ in 0..100 {
        let (q, u) = random_state(&model, &mut rng, 2.0);
        let t = rng.range(0.0, 10.0);
        let d = model.dynamics(&mut ws, t, &q, &u).unwrap();
        let kin = d.kinematics();
        let mm = d.mass_matrix().clone();
        let scale = mm.amax();
        // Symmetric (exactly: the code writes both triangles from one value,
        // but any symmetric assembly passes a round-off bound) and positive
        // definite (Cholesky succeeds, smallest eigenvalue positive).
        assert!((&mm - mm.transpose()).amax() <= 1e-15 * scale);
        assert!(
            mm.clone().cholesky().is_some(),
            "mass matrix not positive definite"
        );
        let ev = mm.clone().symmetric_eigen().eigenvalues;
        assert!(ev.min() > 0.0, "eigenvalues {ev:?}");
        // M_rs = Σ_k m_k v_r^k · v_s^k + ω_r^k · I_k ω_s^k, from the partials.
        let mut m_kane = DMatrix::zeros(nu, nu);
        let mut f_kane = vec![0.0; nu];
        let mut fstar_kane = vec![0.0; nu];
        for id in model.body_ids() {
            let body = model.body(id).unwrap();
            let rot = *kin.rotation(id).unwrap().matrix();
            let i_w = rot * body.inertia() * rot.transpose();
            let w = kin.angular_velocity(id).unwrap();
            let a = d.acceleration(id).unwrap();
            let alpha = d.angular_acceleration(id).unwrap();
            let inertia_torque = i_w * alpha + w.cross(&(i_w * w));
            for r in 0..nu {
                let (vr, wr) = (
                    kin.partial_velocity(id, r).unwrap(),
                    kin.partial_angular_velocity(id, r).unwrap(),
                );
                for s in 0..nu {
                    let (vs, ws_) = (
                        kin.partial_velocity(id, s).unwrap(),
                        kin.partial_angular_velocity(id, s).unwrap(),
                    );
                    m_kane[(r, s)] += body.mass() * vr.dot(&vs) + wr.dot(&(i_w * ws_));
                }
                // F_r: gravity at the mass centre, the load at its point.
                f_kane[r] += vr.dot(&(g * body.mass()));
                if id == ball {
                    f_kane[r] += kin
                        .partial_velocity_of_point(id, &point, r)
                        .unwrap()
                        .dot(&force)
                        + wr.dot(&torque);
                }
                // F*_r = −Σ (v_r · m a + ω_r · (I α + ω × I ω)).
                fstar_kane[r] -= vr.dot(&(a * body.mass())) + wr.dot(&inertia_torque);
            }
        }
        let dm = (&mm - &m_kane).amax() / scale;
        let df = max_abs_diff(d.generalized_active_forces(), &f_kane);
        let udot = d.udot().to_vec();
        let mut fstar = vec![0.0; nu];
        d.generalized_inertia_forces(&udot, &mut fstar).unwrap();
        let dfs = max_abs_diff(&fstar, &fstar_kane);
        // F + F* = 0 at the solved du/dt.
        let sum: Vec<f64> = fstar
            .iter()
            .zip(d.generalized_active_forces())
            .map(|(a, b)| a + b)
            .collect();
        let residual = sum.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // Affine in du/dt: F*(x) − F*(0) = −M x, and F*(αx + (1−α)y) =
        // αF*(x) + (1−α)F*(y).
        let x: Vec<f64> = (0..nu).map(|_| rng.range(-5.0, 5.0)).collect();
        let y: Vec<f64> = (0..nu).map(|_| rng.range(-5.0, 5.0)).collect();
        let (mut fx, mut fy, mut f0, mut fxy) =
            (vec![0.0; nu], vec![0.0; nu], vec![0.0; nu], vec![0.0; nu]);
        d.generalized_inertia_forces(&x, &mut fx).unwrap();
        d.generalized_inertia_forces(&y, &mut fy).unwrap();
        d.generalized_inertia_forces(&vec![0.0; nu], &mut f0)
            .unwrap();
        let al = 0.3;
        let xy: Vec<f64> = x
            .iter()
            .zip(&y)
            .map(|(a, b)| al * a + (1.0 - al) * b)
            .collect();
        d.generalized_inertia_forces(&xy, &mut fxy).unwrap();
        let mx = &mm * DMatrix::from_column_slice(nu, 1, &x);
        let lin = (0..nu)
            .map(|r| (fx[r] - f0[r] + mx[r]).abs())
            .fold(0.0, f64::max);
        let aff = (0..nu)
            .map(|r| (fxy[r] - al * fx[r] - (1.0 - al) * fy[r]).abs())
            .fold(0.0, f64::max);
        for (wst, v) in worst.iter_mut().zip([dm, df, dfs, residual, lin, aff]) {
            *wst = wst.max(v);
        }
        // M entries O(10) kg m², sums of O(nb) products: 1e-14 relative.
        assert!(dm < 1e-13, "M vs Σ partials: relative {dm:e}");
        // F_r: O(100) N from gravity on O(1) lever arms: 1e-12 absolute.
        assert!(df < 1e-12, "F_r vs Σ partials: {df:e}");
        // F*_r: accelerations up to ~1e3 (light wheel, fast spin) times
        // masses ~1: 1e-10 absolute covers their round-off.
        assert!(dfs < 1e-10, "F*_r vs Σ partials · accelerations: {dfs:e}");
        assert!(residual < 1e-10, "F + F* = {sum:?}");
        assert!(
            lin < 1e-11 && aff < 1e-11,
            "F* not affine: {lin:e}, {aff:e}"
        );
    }
    println!(
        "Kane: |M - Σ partials|/|M| {:e}; |F - Σ| {:e}; |F* - Σ| {:e}; |F + F*| {:e}; linearity {:e}; affinity {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]
    );
}
