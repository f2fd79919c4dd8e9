//! The generalized Jacobian (`kane::free_floating`): along a simulated
//! zero-momentum run of the space robot with prescribed arms, and against
//! finite differences of the kinematics for a robot whose arm joints are
//! free coordinates.

use kane::free_floating::{FreeFloating, GeneralizedJacobian, JointRate};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
use kane::{
    Body, BodyId, Joint, Kinematics, Model, ModelBuilder, MultibodySystem, Parent, Workspace,
};
use nalgebra::{Isometry3, Matrix3, Vector3, Vector6};

fn momentum(kin: &Kinematics<'_>) -> Vector6<f64> {
    let p = kin.linear_momentum();
    let l = kin.angular_momentum_about_center_of_mass();
    Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z)
}

fn twist_of(kin: &Kinematics<'_>, body: BodyId, point: &Vector3<f64>) -> Vector6<f64> {
    let v = kin.point_velocity(body, point).unwrap();
    let w = kin.angular_velocity(body).unwrap();
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// The space robot released with zero momentum: u(0) from J* of the
/// satellite's mass centre, then simulated (no forces, prescribed arms).
/// At every sample the arm tips' velocities and angular velocities equal
/// J* θ̇ + J_h h to round-off (h the momentum of the simulated state), and
/// J* θ̇ alone to round-off plus J_h h, where h is the momentum the
/// integration's error leaves in a system that started with none.
#[test]
fn zero_momentum_run_follows_the_generalized_jacobian() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let ff = FreeFloating::new(model).unwrap();
    assert_eq!(ff.joints().len(), 2);
    assert!(ff.joints().iter().all(|j| j.rate == JointRate::Prescribed));
    let mut jac = GeneralizedJacobian::new(&ff);
    let mut ws = Workspace::new(model);
    let scenario = Scenario::seed();
    let q0 = scenario.initial_q();
    let mut rates = [0.0; 2];
    // u(0): the satellite's twist at zero momentum. J* does not depend on u.
    let u0 = {
        let kin = model.kinematics(&mut ws, 0.0, &q0, &[0.0; 6]).unwrap();
        ff.evaluate(&kin, robot.satellite(), &Vector3::zeros(), &mut jac)
            .unwrap();
        ff.joint_rates(&kin, &mut rates).unwrap();
        let t = jac.twist(&rates, &Vector6::zeros()).unwrap();
        let w_body = kin
            .rotation(robot.satellite())
            .unwrap()
            .inverse_transform_vector(&Vector3::new(t[3], t[4], t[5]));
        vec![t[0], t[1], t[2], w_body.x, w_body.y, w_body.z]
    };
    let kin = model.kinematics(&mut ws, 0.0, &q0, &u0).unwrap();
    let h0 = momentum(&kin);
    assert!(h0.norm() < 1e-14, "momentum at release {h0:?}");

    let mut y0 = q0.clone();
    y0.extend(&u0);
    let mut sys = MultibodySystem::new(model);
    let opts = Rk45Options::with_tol(Tolerances {
        rtol: 1e-10,
        atol: 1e-12.into(),
    });
    let mut stepper = Rk45::new(y0.len(), opts).unwrap();
    let nq = model.nq();
    let sol = Integrator::new()
        .output(Output::Interval(0.5))
        .post_step(move |_t, y| {
            model.normalize_quaternions(&mut y[..nq])?;
            Ok(PostStep::Projected)
        })
        .run(&mut sys, &mut stepper, 0.0, &y0, 60.0)
        .unwrap();
    let tips = [
        (robot.yellow_arm(), Vector3::new(-1.0, 0.0, 0.0)),
        (robot.green_arm(), Vector3::new(1.0, 0.0, 0.0)),
    ];
    let (mut worst_general, mut worst_zero, mut worst_h) = (0.0f64, 0.0f64, 0.0f64);
    for (t, y) in sol.iter() {
        let kin = model.kinematics(&mut ws, t, &y[..nq], &y[nq..]).unwrap();
        let h = momentum(&kin);
        worst_h = worst_h.max(h.norm());
        ff.joint_rates(&kin, &mut rates).unwrap();
        for (body, tip) in &tips {
            ff.evaluate(&kin, *body, tip, &mut jac).unwrap();
            let sim = twist_of(&kin, *body, tip);
            let scale = sim.norm();
            let general = jac.twist(&rates, &h).unwrap();
            let zero = jac.twist(&rates, &Vector6::zeros()).unwrap();
            let offset = (jac.momentum_map() * h).norm();
            worst_general = worst_general.max((general - sim).norm() / scale);
            worst_zero = worst_zero.max(((zero - sim).norm() - offset).max(0.0) / scale);
            assert!(
                (general - sim).norm() <= 1e-13 * scale,
                "t = {t}: J* θ̇ + J_h h = {general:?}, simulated {sim:?}"
            );
            assert!(
                (zero - sim).norm() <= offset + 1e-13 * scale,
                "t = {t}: J* θ̇ = {zero:?}, simulated {sim:?}, |J_h h| = {offset:e}"
            );
        }
    }
    println!(
        "max relative |J* θ̇ + J_h h − v| {worst_general:e}, max (|J* θ̇ − v| − |J_h h|)/|v| {worst_zero:e}, max |h| {worst_h:e}"
    );
    // The momentum left by the integration error stays tiny.
    assert!(worst_h < 1e-8, "momentum drift {worst_h:e}");
}

/// The seed scenario has non-zero momentum: the general form J* θ̇ + J_h h
/// still gives every body point's twist.
#[test]
fn general_form_holds_with_momentum() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let ff = FreeFloating::new(model).unwrap();
    let mut jac = GeneralizedJacobian::new(&ff);
    let mut ws = Workspace::new(model);
    let s = Scenario::seed();
    let mut rates = [0.0; 2];
    for t in [0.0, 1.3, 47.0, 185.8] {
        let kin = model
            .kinematics(&mut ws, t, &s.initial_q(), &s.initial_u())
            .unwrap();
        ff.joint_rates(&kin, &mut rates).unwrap();
        let h = momentum(&kin);
        for body in model.body_ids() {
            let p = Vector3::new(0.3, -0.2, 0.1);
            ff.evaluate(&kin, body, &p, &mut jac).unwrap();
            let sim = twist_of(&kin, body, &p);
            let got = jac.twist(&rates, &h).unwrap();
            assert!(
                (got - sim).norm() <= 1e-13 * sim.norm(),
                "t = {t}, body {body:?}: {got:?} vs {sim:?}"
            );
        }
    }
}

/// The space robot's geometry with free arm joints, near the origin.
fn free_arm_robot() -> (Model, [BodyId; 3]) {
    let mut b = ModelBuilder::new();
    let sat = b
        .add_body(
            Body::cuboid("satellite", 5.0, Vector3::new(1.0, 0.2, 0.2)).unwrap(),
            Parent::Ground,
            Joint::free("satellite"),
        )
        .unwrap();
    let yellow = b
        .add_body(
            Body::slender_rod("yellow", 1.25, 1.0, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(-0.5, 0.0, 0.0))
                .unwrap(),
            sat,
            Joint::revolute("yellow hinge", Vector3::y())
                .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
        )
        .unwrap();
    // A prismatic joint at the tip of a bent link, so that both 1-DOF kinds
    // and a child placement are exercised.
    let green = b
        .add_body(
            Body::new(
                "green",
                1.25,
                Vector3::new(0.4, 0.05, 0.0),
                Matrix3::from_diagonal(&Vector3::new(0.01, 0.06, 0.06)),
            )
            .unwrap(),
            sat,
            Joint::revolute("green hinge", Vector3::new(0.1, 0.2, 1.0))
                .with_parent_placement(Isometry3::translation(-0.5, 0.1, 0.0))
                .with_child_placement(Isometry3::new(
                    Vector3::new(0.05, 0.0, 0.02),
                    Vector3::new(0.1, -0.2, 0.3),
                )),
        )
        .unwrap();
    b.add_body(
        Body::sphere("slider", 0.5, 0.05).unwrap(),
        green,
        Joint::prismatic("slide", Vector3::new(1.0, 0.3, 0.0))
            .with_parent_placement(Isometry3::translation(0.8, 0.0, 0.0)),
    )
    .unwrap();
    (b.build().unwrap(), [sat, yellow, green])
}

/// J* against an independent construction from finite differences: the
/// momentum map from the momentum diagnostics at unit speeds (the momentum
/// is linear in u), the base speeds that cancel it, and the point's
/// velocity and the body's angular velocity from central differences of the
/// poses along dq/dt.
#[test]
fn generalized_jacobian_matches_finite_differences() {
    let (model, [_, yellow, green]) = free_arm_robot();
    let ff = FreeFloating::new(&model).unwrap();
    assert_eq!(ff.joints().len(), 3);
    let mut jac = GeneralizedJacobian::new(&ff);
    let mut ws = Workspace::new(&model);
    let att = nalgebra::UnitQuaternion::from_euler_angles(0.4, -0.3, 0.9);
    let q = vec![0.1, -0.2, 0.3, att.w, att.i, att.j, att.k, 0.35, -0.6, 0.12];
    let nu = model.nu();
    // A: momentum per unit speed.
    let mut a = nalgebra::DMatrix::zeros(6, nu);
    for i in 0..nu {
        let mut u = vec![0.0; nu];
        u[i] = 1.0;
        let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
        a.set_column(i, &momentum(&kin));
    }
    let a_b = a.columns(0, 6).into_owned();
    let lu = a_b.lu();
    let pose = |ws: &mut Workspace, q: &[f64], body: BodyId, p: &Vector3<f64>| {
        let kin = model.kinematics(ws, 0.0, q, &vec![0.0; nu]).unwrap();
        let r = *kin.rotation(body).unwrap().matrix();
        (kin.origin(body).unwrap() + r * p, r)
    };
    for (c, j) in ff.joints().iter().enumerate() {
        let JointRate::Speed(r) = j.rate else {
            panic!("free joints expected")
        };
        // Unit rate of joint c, base speeds cancelling the momentum.
        let ub = lu.solve(&(-a.column(r).into_owned())).unwrap();
        let mut u = vec![0.0; nu];
        u[..6].copy_from_slice(ub.as_slice());
        u[r] = 1.0;
        let mut qdot = vec![0.0; model.nq()];
        model.qdot(&q, &u, &mut qdot).unwrap();
        let eps = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qdot).map(|(x, d)| x + eps * d).collect();
        let qm: Vec<f64> = q.iter().zip(&qdot).map(|(x, d)| x - eps * d).collect();
        for (body, p) in [
            (yellow, Vector3::new(-1.0, 0.0, 0.0)),
            (green, Vector3::new(0.7, 0.1, -0.05)),
            (
                BodyId::clone(&model.body_ids().last().unwrap()),
                Vector3::zeros(),
            ),
        ] {
            let kin = model.kinematics(&mut ws, 0.0, &q, &vec![0.0; nu]).unwrap();
            ff.evaluate(&kin, body, &p, &mut jac).unwrap();
            let (xp, rp) = pose(&mut ws, &qp, body, &p);
            let (xm, rm) = pose(&mut ws, &qm, body, &p);
            let v = (xp - xm) / (2.0 * eps);
            let dr = rp * rm.transpose();
            let w = Vector3::new(
                dr[(2, 1)] - dr[(1, 2)],
                dr[(0, 2)] - dr[(2, 0)],
                dr[(1, 0)] - dr[(0, 1)],
            ) / (4.0 * eps);
            let fd = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            let col = Vector6::from_iterator(jac.j_star().column(c).iter().copied());
            assert!(
                (col - fd).norm() <= 1e-8 * (1.0 + fd.norm()),
                "joint {c}, body {body:?}: J* column {col:?}, finite differences {fd:?}"
            );
        }
    }
}

/// Systems that are not free-floating are refused with the joint named.
#[test]
fn non_free_floating_systems_are_refused() {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::sphere("base", 1.0, 0.1).unwrap(),
            Parent::Ground,
            Joint::free("f"),
        )
        .unwrap();
    b.add_body(
        Body::sphere("ball", 1.0, 0.1).unwrap(),
        base,
        Joint::spherical("shoulder"),
    )
    .unwrap();
    let err = FreeFloating::new(&b.build().unwrap()).unwrap_err();
    assert!(err.to_string().contains("shoulder"), "{err}");

    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("arm", 1.0, 0.1).unwrap(),
        Parent::Ground,
        Joint::revolute("pin", Vector3::z()),
    )
    .unwrap();
    let err = FreeFloating::new(&b.build().unwrap()).unwrap_err();
    assert!(err.to_string().contains("pin"), "{err}");
}

/// The computation frame's velocity (`Kinematics::computation_frame_velocity`):
/// the free root's translation rate in world components, `R_p (u₀, u₁, u₂)`
/// for a root joint frame turned by `R_p` (found here from the placement
/// alone), whatever the root's angular speeds; the origin of body 0 moves
/// with it (the root's child frame sits on its joint origin). Zero without a
/// free root.
#[test]
fn computation_frame_velocity_is_the_free_roots_translation_rate() {
    let placement = Isometry3::new(Vector3::new(0.3, -0.1, 0.2), Vector3::new(0.4, -0.7, 0.25));
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 3.0, Vector3::new(0.4, 0.3, 0.2)).unwrap(),
            Parent::Ground,
            Joint::free("base").with_parent_placement(placement),
        )
        .unwrap();
    b.add_body(
        Body::solid_cylinder("arm", 0.5, 0.02, 0.3, Vector3::x()).unwrap(),
        base,
        Joint::revolute("hinge", Vector3::z())
            .with_parent_placement(Isometry3::translation(0.2, 0.1, 0.0)),
    )
    .unwrap();
    let model = b.build().unwrap();
    let mut q = model.neutral_q();
    q[3..7].copy_from_slice(&[0.8, 0.1, -0.5, 0.3]);
    q[7] = 0.6;
    let u = [1.5, -2.0, 0.7, 0.9, -0.4, 1.1, 0.3];
    let mut ws = Workspace::new(&model);
    let kin = model.kinematics(&mut ws, 0.0, &q, &u).unwrap();
    let expected = placement.rotation * Vector3::new(u[0], u[1], u[2]);
    let got = kin.computation_frame_velocity();
    assert!((got - expected).norm() < 1e-14, "{got} vs {expected}");
    let origin_velocity = kin.velocity(base).unwrap();
    assert!(
        (origin_velocity - expected).norm() < 1e-14,
        "{origin_velocity}"
    );

    let mut b = ModelBuilder::new();
    b.add_body(
        Body::cuboid("link", 1.0, Vector3::new(0.1, 0.1, 0.1)).unwrap(),
        Parent::Ground,
        Joint::revolute("hinge", Vector3::y()),
    )
    .unwrap();
    let fixed = b.build().unwrap();
    let mut ws = Workspace::new(&fixed);
    let kin = fixed.kinematics(&mut ws, 0.0, &[0.4], &[1.2]).unwrap();
    assert_eq!(kin.computation_frame_velocity(), Vector3::zeros());
}
