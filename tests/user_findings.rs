//! Findings of a new user's first programs (issue 15), each with the test
//! that failed on the code before its fix.

use kane::ode::{Integrator, Output, Rk45, Rk45Options, StepOptions, Tolerances};
use kane::{Body, Joint, ModelBuilder, MultibodySystem, Parent};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A sphere (isotropic inertia: ω stays constant without torques) on a free
/// joint to the ground.
fn free_sphere() -> kane::Model {
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("ball", 2.0, 0.5).unwrap(),
        Parent::Ground,
        Joint::free("float"),
    )
    .unwrap();
    b.build().unwrap()
}

// ----- 1. a non-unit quaternion must not slow the rotation down -----------

#[test]
fn a_quaternion_of_norm_two_turns_the_body_at_omega() {
    // Before the fix the attitude q/|q| turned at ω/|q|: 0.150 rad here.
    let model = free_sphere();
    let y0 = [
        0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3,
    ];
    let mut system = MultibodySystem::new(&model);
    let options = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-11,
                atol: 1e-12.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    };
    let mut stepper = Rk45::new(y0.len(), options).unwrap();
    let solution = Integrator::new()
        .output(Output::Final)
        .run(&mut system, &mut stepper, 0.0, &y0, 1.0)
        .unwrap();
    let q = &solution.y_final[3..7];
    let attitude = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    // A rotation about body z (= E z, the axis does not move) by 0.3 rad.
    let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
    assert!(attitude.angle_to(&expected) < 1e-9, "{}", attitude.angle());
    assert!((attitude.angle() - 0.3).abs() < 1e-9);
    // ½ q ⊗ (0, ω) is orthogonal to q: the norm is kept.
    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((norm - 2.0).abs() < 1e-9, "{norm}");
}

#[test]
fn quaternion_rates_scale_with_the_norm() {
    // dq/dt = ½ q ⊗ (0, ω) is linear in q: doubling q doubles the rate, and
    // the rate is orthogonal to q.
    let model = free_sphere();
    let u = [0.1, 0.2, 0.3, 0.4, -0.5, 0.6];
    let q1 = [1.0, 2.0, 3.0, 0.6, 0.0, 0.8, 0.0];
    let q2 = [1.0, 2.0, 3.0, 1.2, 0.0, 1.6, 0.0];
    let (mut d1, mut d2) = ([0.0; 7], [0.0; 7]);
    model.qdot(&q1, &u, &mut d1).unwrap();
    model.qdot(&q2, &u, &mut d2).unwrap();
    for i in 3..7 {
        assert!((d2[i] - 2.0 * d1[i]).abs() < 1e-15, "{i}");
    }
    let dot: f64 = (3..7).map(|i| q2[i] * d2[i]).sum();
    assert!(dot.abs() < 1e-15);
    // ½ (w, x, y, z) ⊗ (0, p, r, s) written out, at q1 = (0.6, 0, 0.8, 0)
    // and ω = (0.4, -0.5, 0.6): w p + y s = 0.24 + 0.48, ...
    let expected = [
        0.5 * (-0.8 * -0.5),
        0.5 * (0.6 * 0.4 + 0.8 * 0.6),
        0.5 * (0.6 * -0.5),
        0.5 * (0.6 * 0.6 - 0.8 * 0.4),
    ];
    for i in 0..4 {
        assert!((d1[3 + i] - expected[i]).abs() < 1e-15, "{i}");
    }
}

// ----- 2. ids do not cross models -----------------------------------------

fn chain(names: [&str; 3]) -> (kane::Model, Vec<kane::BodyId>) {
    let mut b = ModelBuilder::new();
    let mut ids = Vec::new();
    let mut parent = Parent::Ground;
    for name in names {
        let id = b
            .add_body(
                Body::sphere(name, 1.0, 0.1).unwrap(),
                parent,
                Joint::revolute(format!("{name}_joint"), Vector3::z()),
            )
            .unwrap();
        ids.push(id);
        parent = Parent::Body(id);
    }
    (b.build().unwrap(), ids)
}

#[test]
fn a_body_id_of_another_model_is_refused() {
    // Before the fix an in-range id of model `a` silently named the body of
    // the same index in model `b`.
    let (a, ids_a) = chain(["a0", "a1", "a2"]);
    let (b, ids_b) = chain(["b0", "b1", "b2"]);
    assert_eq!(b.body(ids_b[1]).unwrap().name(), "b1");
    assert_eq!(a.body(ids_a[1]).unwrap().name(), "a1");
    let err = b.body(ids_a[1]).unwrap_err();
    assert!(
        matches!(err, kane::EvalError::ForeignBody { index: 1, .. }),
        "{err}"
    );
    assert!(matches!(
        b.parent(ids_a[2]),
        Err(kane::EvalError::ForeignBody { index: 2, .. })
    ));
    let mut ws = kane::Workspace::new(&b);
    let kin = b.kinematics(&mut ws, 0.0, &[0.0; 3], &[0.0; 3]).unwrap();
    assert!(matches!(
        kin.origin(ids_a[0]),
        Err(kane::EvalError::ForeignBody { .. })
    ));
    // By name, the same body carries over.
    assert_eq!(b.body_id("b1"), Some(ids_b[1]));
    assert_eq!(b.joint_id("b2_joint"), Some(ids_b[2]));
    assert_eq!(b.joint_id("a2_joint"), None);
    assert_eq!(b.joint_id("b1"), None, "a body name is not a joint name");
}

#[test]
fn ids_of_the_builder_hold_in_the_model_and_its_clones() {
    let (a, ids) = chain(["x", "y", "z"]);
    let clone = a.clone();
    for (k, id) in ids.iter().enumerate() {
        assert_eq!(clone.body(*id).unwrap().name(), ["x", "y", "z"][k]);
        assert_eq!(a.body_ids().nth(k), Some(*id));
    }
    assert_eq!(clone.parent(ids[2]).unwrap(), Some(ids[1]));
    assert_eq!(a.speed_body(1).unwrap(), ids[1]);
    assert_eq!(a.subtree(ids[1]).unwrap().collect::<Vec<_>>(), ids[1..]);
}

#[test]
fn a_parent_from_another_builder_is_refused() {
    let (_, ids) = chain(["p0", "p1", "p2"]);
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("root", 1.0, 0.1).unwrap(),
        Parent::Ground,
        Joint::free("float"),
    )
    .unwrap();
    let err = b
        .add_body(
            Body::sphere("child", 1.0, 0.1).unwrap(),
            ids[0],
            Joint::spherical("ball"),
        )
        .unwrap_err();
    assert!(
        matches!(err, kane::BuildError::ForeignBody { index: 0, .. }),
        "{err}"
    );
}

// ----- 9. inertia tensors from CAD exports ---------------------------------

#[test]
fn a_tensor_asymmetric_at_seven_digits_is_symmetrized() {
    use kane::{BuildError, InertiaDefect};
    use nalgebra::Matrix3;
    // Before the fix a 1e-7 relative asymmetry was refused as NotSymmetric.
    let i = |eps: f64| Matrix3::new(2.0, 0.1 + 2.0 * eps, 0.0, 0.1, 3.0, 0.0, 0.0, 0.0, 4.0);
    let body = Body::new("cad", 1.0, Vector3::zeros(), i(1e-7 * 4.0 / 2.0)).unwrap();
    let stored = body.inertia();
    assert_eq!(*stored, stored.transpose(), "stored symmetric");
    // The symmetric part: the mean of the two entries.
    assert!((stored[(0, 1)] - (0.1 + 2e-7)).abs() < 1e-15);
    assert_eq!(stored[(0, 0)], 2.0);
    // Asymmetric at 1e-4 of the largest entry: refused.
    let err = Body::new("cad", 1.0, Vector3::zeros(), i(1e-4 * 4.0 / 2.0)).unwrap_err();
    assert_eq!(
        err,
        BuildError::InvalidInertia {
            body: "cad".into(),
            defect: InertiaDefect::NotSymmetric
        }
    );
    // The limit is relative to the largest entry: 1e-6 of it is accepted,
    // 2e-6 is not.
    assert!(Body::new("cad", 1.0, Vector3::zeros(), i(0.99e-6 * 4.0 / 2.0)).is_ok());
    assert!(Body::new("cad", 1.0, Vector3::zeros(), i(2e-6 * 4.0 / 2.0)).is_err());
}

// ----- 15. tests that kill the surviving mutants ----------------------------

fn end_rod(name: &str, mass: f64, length: f64) -> Body {
    Body::slender_rod(name, mass, length, Vector3::x())
        .unwrap()
        .with_center_of_mass(Vector3::new(0.5 * length, 0.0, 0.0))
        .unwrap()
}

#[test]
fn point_acceleration_off_the_root_matches_finite_differences() {
    // A planar double pendulum under gravity: the second link's origin is
    // 1 m from the root's, so a sign slip in the body position offset shows.
    let mut b = ModelBuilder::new();
    let first = b
        .add_body(
            end_rod("upper", 1.0, 1.0),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z()),
        )
        .unwrap();
    let second = b
        .add_body(
            end_rod("lower", 0.7, 0.8),
            first,
            Joint::revolute("elbow", Vector3::z())
                .with_parent_placement(nalgebra::Isometry3::translation(1.0, 0.0, 0.0)),
        )
        .unwrap();
    b.add_force(kane::UniformGravity {
        acceleration: Vector3::new(0.0, -9.81, 0.0),
    });
    let model = b.build().unwrap();
    let mut ws = kane::Workspace::new(&model);
    let (q, u) = ([0.3, 0.7], [0.4, -0.9]);
    let point = Vector3::new(0.6, 0.1, 0.05);
    let d = model.dynamics(&mut ws, 0.0, &q, &u).unwrap();
    let udot = [d.udot()[0], d.udot()[1]];
    let a = d.point_acceleration(second, &point).unwrap();
    // Central differences of the point's velocity along (dq, du) = (u, du/dt)
    // h: O(h²) accurate.
    let h = 1e-5;
    let mut v = [Vector3::zeros(); 2];
    for (slot, s) in v.iter_mut().zip([1.0, -1.0]) {
        let qs = [q[0] + s * h * u[0], q[1] + s * h * u[1]];
        let us = [u[0] + s * h * udot[0], u[1] + s * h * udot[1]];
        let kin = model.kinematics(&mut ws, 0.0, &qs, &us).unwrap();
        *slot = kin.point_velocity(second, &point).unwrap();
    }
    let fd = (v[0] - v[1]) / (2.0 * h);
    assert!((a - fd).norm() < 1e-7 * fd.norm(), "{a:?} vs {fd:?}");
    assert!(fd.norm() > 1.0, "a non-trivial case");
}

#[test]
fn a_joint_force_on_a_prescribed_hinge_is_netted_from_the_drive_force() {
    // A rod hung from its end on a prescribed hinge θ = A sin(ω t), no
    // gravity, with a motor torque τ0 on the same hinge: the drive supplies
    // the rest of I θ'', τ = (m L²/3) θ'' − τ0 (a fixed axis through a
    // principal axis of the rod: no gyroscopic torque about it).
    let (m, l, amp, w, tau0, t) = (1.5, 1.2, 0.4, 2.0, 0.7, 0.4);
    let mut b = ModelBuilder::new();
    // A free body elsewhere, so that the model has speeds.
    b.add_body(
        Body::sphere("probe", 1.0, 0.1).unwrap(),
        Parent::Ground,
        Joint::free("float"),
    )
    .unwrap();
    let rod = b
        .add_body(
            end_rod("rod", m, l),
            Parent::Ground,
            Joint::revolute("hinge", Vector3::z()).prescribed(kane::motion::Sinusoid::new(amp, w)),
        )
        .unwrap();
    b.add_force(kane::JointForce::new(rod, move |_, _, _| tau0));
    let model = b.build().unwrap();
    let mut ws = kane::Workspace::new(&model);
    let d = model
        .dynamics(&mut ws, t, &model.neutral_q(), &[0.0; 6])
        .unwrap();
    let mut out = d.drive_forces();
    out[0].force = f64::NAN;
    d.drive_forces_into(&mut out).unwrap();
    let theta_dd = -amp * w * w * (w * t).sin();
    let expected = m * l * l / 3.0 * theta_dd - tau0;
    assert_eq!(out[0].body, rod);
    assert!(
        (out[0].force - expected).abs() < 1e-12,
        "{} vs {expected}",
        out[0].force
    );
}

#[test]
fn a_quaternion_whose_squares_underflow_is_degenerate() {
    // |q|² = 1e-400 underflows to 0 while the plain sum of the entries does
    // not: the check must square the entries.
    let model = free_sphere();
    let q = [0.0, 0.0, 0.0, 1e-200, 0.0, 0.0, 0.0];
    let err = model.qdot(&q, &[0.0; 6], &mut [0.0; 7]).unwrap_err();
    assert!(
        matches!(err, kane::EvalError::DegenerateQuaternion { index: 3, .. }),
        "{err:?}"
    );
    // A small but representable norm is fine.
    let q = [0.0, 0.0, 0.0, 1e-100, 0.0, 0.0, 0.0];
    assert!(model.qdot(&q, &[0.0; 6], &mut [0.0; 7]).is_ok());
}

// ----- 8. results that outlive the workspace --------------------------------

#[test]
fn drive_forces_momenta_energy_and_world_inertia_by_body() {
    use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    let (drives, into) = {
        let mut ws = kane::Workspace::new(model);
        let d = model.dynamics(&mut ws, 2.0, &q, &u).unwrap();
        let mut into = vec![
            kane::DriveForce {
                body: model.body_ids().next().unwrap(),
                joint: String::new(),
                force: f64::NAN,
            };
            model.num_prescribed()
        ];
        d.drive_forces_into(&mut into).unwrap();
        (d.drive_forces(), into)
    };
    assert_eq!(model.num_prescribed(), 2);
    assert_eq!(drives.len(), 2);
    assert_eq!(drives, into, "the same element type, the same entries");
    for d in &drives {
        assert_eq!(model.joint(d.body).unwrap().name(), d.joint);
        assert!(model.joint(d.body).unwrap().is_prescribed());
    }
    let mut ws = kane::Workspace::new(model);
    let kin = model.kinematics(&mut ws, 2.0, &q, &u).unwrap();
    // No force elements: the total energy is the kinetic energy.
    assert_eq!(kin.total_energy().unwrap(), kin.kinetic_energy());
    // The bodies' momenta sum to the system's.
    let point = Vector3::new(5.0e6, 3.0e6, 4.0e6);
    let (mut p, mut h) = (Vector3::zeros(), Vector3::zeros());
    for id in model.body_ids() {
        p += kin.body_linear_momentum(id).unwrap();
        h += kin.body_angular_momentum_about(id, &point).unwrap();
        // World-axis inertia: R I_c Rᵀ.
        let r = kin.rotation(id).unwrap();
        let expected = r.matrix() * model.body(id).unwrap().inertia() * r.matrix().transpose();
        let got = kin.body_inertia_in_world(id).unwrap();
        assert!(
            (got - expected).amax() < 1e-15,
            "{}",
            model.body(id).unwrap().name()
        );
    }
    let p_sys = kin.linear_momentum();
    let h_sys = kin.angular_momentum_about(&point);
    assert!((p - p_sys).norm() < 1e-14 * p_sys.norm());
    assert!(
        (h - h_sys).norm() < 1e-12 * h_sys.norm(),
        "{h:?} vs {h_sys:?}"
    );
    // One body alone, by hand: the satellite's m v_c.
    let sat = model.body_id("satellite").unwrap();
    let m = model.body(sat).unwrap().mass();
    let v_c = kin.velocity(sat).unwrap();
    assert!((kin.body_linear_momentum(sat).unwrap() - v_c * m).norm() < 1e-15 * m * v_c.norm());
    // A gravity model adds the potential energy.
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("ball", 2.0, 0.1).unwrap(),
        Parent::Ground,
        Joint::free("float"),
    )
    .unwrap();
    b.add_force(kane::UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let ball = b.build().unwrap();
    let mut ws = kane::Workspace::new(&ball);
    let kin = ball
        .kinematics(
            &mut ws,
            0.0,
            &[0.0, 0.0, 3.0, 1.0, 0.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        )
        .unwrap();
    // T = ½ 2 1² = 1 J, V = m g h = 2 · 9.81 · 3 J.
    assert!((kin.total_energy().unwrap() - (1.0 + 2.0 * 9.81 * 3.0)).abs() < 1e-12);
}

// ----- 7. states by name -------------------------------------------------------

#[test]
fn states_are_built_and_read_by_joint_name_or_id() {
    use kane::{EvalError, State};
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 4.0, Vector3::new(1.0, 0.6, 0.4)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let arm = b
        .add_body(
            end_rod("arm", 1.0, 1.0),
            base,
            Joint::revolute("hinge", Vector3::z()),
        )
        .unwrap();
    b.add_body(
        Body::sphere("head", 0.5, 0.1).unwrap(),
        arm,
        Joint::spherical("ball")
            .with_parent_placement(nalgebra::Isometry3::translation(1.0, 0.0, 0.0))
            .with_child_placement(nalgebra::Isometry3::translation(0.0, 0.2, 0.0)),
    )
    .unwrap();
    b.add_body(
        Body::sphere("slide", 0.3, 0.1).unwrap(),
        base,
        Joint::prismatic("rail", Vector3::y()),
    )
    .unwrap();
    b.add_body(
        end_rod("driven", 0.2, 0.5),
        base,
        Joint::revolute("motor", Vector3::x()).prescribed(kane::motion::Sinusoid::new(0.1, 1.0)),
    )
    .unwrap();
    let model = b.build().unwrap();
    // q = float 7, hinge 1, ball 4, rail 1 = 13; u = 6 + 1 + 3 + 1 = 11.
    assert_eq!((model.nq(), model.nu()), (13, 11));

    let attitude = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
    let ball_attitude = UnitQuaternion::from_euler_angles(-0.4, 0.5, 0.6);
    let mut s = State::new(&model);
    s.set_free_pose("float", Vector3::new(1.0, 2.0, 3.0), attitude)
        .unwrap()
        .set_free_velocity(
            base,
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::new(0.4, 0.5, 0.6),
        )
        .unwrap()
        .set_coordinate("hinge", 0.7)
        .unwrap()
        .set_rate(arm, -0.8)
        .unwrap()
        .set_spherical_orientation("ball", ball_attitude)
        .unwrap()
        .set_spherical_angular_velocity("ball", Vector3::new(0.9, 1.0, 1.1))
        .unwrap()
        .set_coordinate(String::from("rail"), 0.25)
        .unwrap()
        .set_rate("rail", 1.2)
        .unwrap();
    // The layout by hand: q = (p, quat, hinge, ball quat, rail),
    // u = (v, ω, hinge rate, ball ω, rail rate).
    let a = attitude.quaternion();
    let c = ball_attitude.quaternion();
    let expected = [
        1.0, 2.0, 3.0, a.w, a.i, a.j, a.k, 0.7, c.w, c.i, c.j, c.k, 0.25, // q
        0.1, 0.2, 0.3, 0.4, 0.5, 0.6, -0.8, 0.9, 1.0, 1.1, 1.2, // u
    ];
    assert_eq!(s.y(), expected);
    assert_eq!(s.q(), &expected[..13]);
    assert_eq!(s.u(), &expected[13..]);
    // Offsets in q, u and y.
    let ball = model.joint_id("ball").unwrap();
    let o = model.state_offsets(ball).unwrap();
    assert_eq!((o.q, o.u, o.y_q, o.y_u), (8..12, 7..10, 8..12, 20..23));
    let motor = model.joint_id("motor").unwrap();
    let o = model.state_offsets(motor).unwrap();
    assert!(o.q.is_empty() && o.u.is_empty() && o.y_u.is_empty());
    // Read back.
    let (p, r) = s.free_pose(base).unwrap();
    assert_eq!(p, Vector3::new(1.0, 2.0, 3.0));
    assert!(r.angle_to(&attitude) < 1e-15);
    assert_eq!(
        s.free_velocity("float").unwrap(),
        (Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, 0.5, 0.6))
    );
    assert_eq!(s.coordinate(arm).unwrap(), 0.7);
    assert_eq!(s.rate("hinge").unwrap(), -0.8);
    assert!(
        s.spherical_orientation("ball")
            .unwrap()
            .angle_to(&ball_attitude)
            < 1e-15
    );
    assert_eq!(
        s.spherical_angular_velocity(ball).unwrap(),
        Vector3::new(0.9, 1.0, 1.1)
    );
    assert_eq!(
        (s.coordinate("rail").unwrap(), s.rate("rail").unwrap()),
        (0.25, 1.2)
    );
    // The kinematics agree: the base origin and attitude are the pose set.
    let mut ws = kane::Workspace::new(&model);
    let kin = model.kinematics(&mut ws, 0.0, s.q(), s.u()).unwrap();
    assert!((kin.origin(base).unwrap() - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-15);
    assert!(kin.orientation(base).unwrap().angle_to(&attitude) < 1e-15);
    // A quaternion read back is q/|q|.
    let mut y = s.clone().into_y();
    y[8..12].iter_mut().for_each(|x| *x *= 3.0);
    let scaled = State::from_y(&model, &y).unwrap();
    assert!(
        scaled
            .spherical_orientation("ball")
            .unwrap()
            .angle_to(&ball_attitude)
            < 1e-15
    );
    // Errors: wrong kind, prescribed, unknown name, wrong length, foreign id.
    let err = s.set_coordinate("float", 1.0).unwrap_err();
    assert_eq!(
        err,
        EvalError::JointKindMismatch {
            joint: "float".into(),
            expected: "revolute or prismatic",
            kind: "free"
        }
    );
    assert!(matches!(
        s.free_pose("ball"),
        Err(EvalError::JointKindMismatch {
            kind: "spherical",
            expected: "free",
            ..
        })
    ));
    assert!(matches!(
        s.spherical_orientation("rail"),
        Err(EvalError::JointKindMismatch {
            kind: "prismatic",
            ..
        })
    ));
    assert!(matches!(
        s.coordinate("motor"),
        Err(EvalError::JointKindMismatch {
            kind: "prescribed revolute",
            ..
        })
    ));
    assert_eq!(
        s.rate("elbow").unwrap_err(),
        EvalError::UnknownName {
            name: "elbow".into()
        }
    );
    assert!(
        matches!(s.rate("head"), Err(EvalError::UnknownName { .. })),
        "a body name is not a joint name"
    );
    assert!(matches!(
        State::from_y(&model, &[0.0; 3]),
        Err(EvalError::StateLength { expected: 24, .. })
    ));
    let other = free_sphere();
    let foreign = other.body_ids().next().unwrap();
    assert!(matches!(
        s.free_pose(foreign),
        Err(EvalError::ForeignBody { .. })
    ));
}
