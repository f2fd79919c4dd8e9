//! State and evaluation errors.

use super::*;

// ----- states and evaluation ---------------------------------------------------------------

#[test]
fn wrong_state_lengths_are_reported() {
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let (q, u) = good_state();
    let mut udot = vec![0.0; 10];
    let mut qdot = vec![0.0; 12];
    let sl = |what, expected, found| EvalError::StateLength {
        what,
        expected,
        found,
    };
    assert_eq!(
        model
            .udot(&mut ws, 0.0, &q[..11], &u, &mut udot)
            .unwrap_err(),
        sl("q", 12, 11)
    );
    assert_eq!(
        model
            .udot(&mut ws, 0.0, &q, &[0.0; 11], &mut udot)
            .unwrap_err(),
        sl("u", 10, 11)
    );
    assert_eq!(
        model.udot(&mut ws, 0.0, &q, &u, &mut [0.0; 9]).unwrap_err(),
        sl("du/dt", 10, 9)
    );
    assert_eq!(
        model.kinematics(&mut ws, 0.0, &[], &u).unwrap_err(),
        sl("q", 12, 0)
    );
    assert_eq!(
        model.dynamics(&mut ws, 0.0, &q, &u[..3]).unwrap_err(),
        sl("u", 10, 3)
    );
    assert_eq!(
        model.qdot(&q, &u, &mut qdot[..10]).unwrap_err(),
        sl("dq/dt", 12, 10)
    );
    assert_eq!(
        model.qdot(&q[..7], &u, &mut qdot).unwrap_err(),
        sl("q", 12, 7)
    );
    // generalized_inertia_forces checks its vectors too.
    let d = model.dynamics(&mut ws, 0.0, &q, &u).unwrap();
    assert_eq!(
        d.generalized_inertia_forces(&[0.0; 4], &mut [0.0; 10])
            .unwrap_err(),
        sl("du/dt", 10, 4)
    );
}

#[test]
fn non_finite_states_name_the_vector_and_index() {
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let (q, u) = good_state();
    let mut udot = vec![0.0; 10];
    for (bad, idx) in [(f64::NAN, 7), (f64::INFINITY, 0), (f64::NEG_INFINITY, 11)] {
        let mut qb = q.clone();
        qb[idx] = bad;
        let err = model.udot(&mut ws, 0.0, &qb, &u, &mut udot).unwrap_err();
        assert!(
            matches!(err, EvalError::NonFiniteState { what: "q", index, value } if index == idx && (value == bad || value.is_nan() && bad.is_nan())),
            "{err:?}"
        );
        let mut ub = u.clone();
        ub[idx.min(9)] = bad;
        let err = model.kinematics(&mut ws, 0.0, &q, &ub).unwrap_err();
        assert!(
            matches!(err, EvalError::NonFiniteState { what: "u", index, .. } if index == idx.min(9)),
            "{err:?}"
        );
    }
    for t in [f64::NAN, f64::INFINITY] {
        let err = model.udot(&mut ws, t, &q, &u, &mut udot).unwrap_err();
        assert!(
            matches!(
                err,
                EvalError::NonFiniteState {
                    what: "t",
                    index: 0,
                    ..
                }
            ),
            "{err:?}"
        );
    }
}

#[test]
fn zero_quaternion_is_degenerate_and_names_the_joint() {
    let model = test_model();
    let mut ws = Workspace::new(&model);
    let (q, u) = good_state();
    let mut udot = vec![0.0; 10];
    // The free joint's quaternion at q[3..7], the spherical one at q[8..12].
    for (joint, at) in [("float", 3), ("wrist", 8)] {
        let mut qb = q.clone();
        qb[at..at + 4].iter_mut().for_each(|x| *x = 0.0);
        let err = model.udot(&mut ws, 0.0, &qb, &u, &mut udot).unwrap_err();
        assert_eq!(
            err,
            EvalError::DegenerateQuaternion {
                joint: joint.into(),
                index: at,
                norm: 0.0
            }
        );
    }
}

#[test]
fn workspace_of_another_model_is_rejected() {
    let model = test_model();
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::sphere("s", 1.0, 0.1).unwrap(),
        Parent::Ground,
        Joint::free("f"),
    )
    .unwrap();
    let other = b.build().unwrap();
    let mut ws = Workspace::new(&other);
    let (q, u) = good_state();
    let mut udot = vec![0.0; 10];
    let want = EvalError::WorkspaceMismatch {
        ws_bodies: 1,
        ws_nu: 6,
        bodies: 3,
        nu: 10,
    };
    assert_eq!(
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap_err(),
        want
    );
    assert_eq!(model.kinematics(&mut ws, 0.0, &q, &u).unwrap_err(), want);
    assert_eq!(model.dynamics(&mut ws, 0.0, &q, &u).unwrap_err(), want);
}

#[test]
fn prescribed_motion_returning_nan_is_a_non_finite_input() {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::sphere("base", 1.0, 0.2).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    // Fine before t = 1, NaN acceleration after.
    let motion = FnMotion::new(|t: f64| MotionSample {
        position: 0.1 * t,
        velocity: 0.1,
        acceleration: if t < 1.0 { 0.0 } else { f64::NAN },
    });
    b.add_body(
        Body::slender_rod("arm", 0.3, 0.5, Vector3::x()).unwrap(),
        base,
        Joint::revolute("elbow", Vector3::z()).prescribed(motion),
    )
    .unwrap();
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let q = model.neutral_q();
    let u = vec![0.1; 6];
    let mut udot = vec![0.0; 6];
    model.udot(&mut ws, 0.5, &q, &u, &mut udot).unwrap();
    let err = model.udot(&mut ws, 2.5, &q, &u, &mut udot).unwrap_err();
    match err {
        EvalError::NonFiniteInput { source_name, t } => {
            assert!(source_name.contains("elbow"), "{source_name}");
            assert_eq!(t, 2.5);
        }
        other => panic!("expected NonFiniteInput, got {other:?}"),
    }
}

#[test]
fn singular_mass_matrix_names_the_speed_body_and_joint() {
    // A point mass on a spherical joint at its own position, carrying a
    // prescribed point mass at the same point: the ball's speeds move no
    // inertia. The subtree is not rigid (the child's joint moves), so
    // build() cannot decide it; the first evaluation does.
    let mut b = ModelBuilder::new();
    let bob = b
        .add_body(
            Body::point_mass("bob", 1.0).unwrap(),
            Parent::Ground,
            Joint::spherical("ball"),
        )
        .unwrap();
    b.add_body(
        Body::point_mass("bead", 0.5).unwrap(),
        bob,
        Joint::revolute("spin", Vector3::z()).prescribed(Sinusoid::new(0.1, 1.0)),
    )
    .unwrap();
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let err = model
        .udot(
            &mut ws,
            0.0,
            &model.neutral_q(),
            &[0.1, 0.2, 0.3],
            &mut [0.0; 3],
        )
        .unwrap_err();
    assert!(
        matches!(err, EvalError::MassMatrixNotPositiveDefinite { index: 0, ref speed, ref body, ref joint, pivot }
            if speed == "ball/wx" && body == "bob" && joint == "ball" && pivot <= 0.0),
        "{err:?}"
    );
}

/// A finite but huge state (ω = 1e300) overflows the velocity products:
/// both du/dt methods and the dynamics view refuse it with a typed error
/// naming a speed, rather than returning an infinite du/dt with `Ok`.
#[test]
fn overflowing_state_is_refused_not_returned() {
    for method in [
        ForwardDynamics::MassMatrix,
        ForwardDynamics::ArticulatedBody,
    ] {
        let model = test_model().with_forward_dynamics(method);
        let mut ws = Workspace::new(&model);
        let (q, mut u) = good_state();
        // The free joint's six speeds and the shoulder: whichever of them
        // are the angular ones, their squares overflow.
        for (i, x) in u.iter_mut().take(7).enumerate() {
            *x = if i % 2 == 0 { 1e300 } else { -1e300 };
        }
        let mut udot = vec![0.0; model.nu()];
        let err = model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap_err();
        match &err {
            EvalError::Overflow {
                what,
                index,
                speed,
                t,
            } => {
                assert_eq!(*what, "du/dt");
                assert_eq!(
                    speed,
                    model.speed_name(*index).unwrap(),
                    "{method:?}: {err}"
                );
                assert_eq!(*t, 0.0);
            }
            other => panic!("{method:?}: expected Overflow, got {other:?}"),
        }
        // Through the ODE layer's system, the overflow is a non-finite
        // derivative (the stepper rejects the step and retries it shorter),
        // not an error that ends the run.
        let mut sys = kane::MultibodySystem::new(&model);
        let y: Vec<f64> = q.iter().chain(&u).copied().collect();
        let mut dydt = vec![0.0; y.len()];
        kane::ode::OdeSystem::rhs(&mut sys, 0.0, &y, &mut dydt).unwrap();
        assert!(dydt[model.nq()..].iter().any(|x| !x.is_finite()));
        let mut qdot = vec![0.0; model.nq()];
        assert!(
            model
                .state_derivative(&mut ws, 0.0, &q, &u, &mut qdot, &mut udot)
                .is_err()
        );
        assert!(model.dynamics(&mut ws, 0.0, &q, &u).is_err());
        // The same model at a sane state still evaluates.
        let (q, u) = good_state();
        model.udot(&mut ws, 0.0, &q, &u, &mut udot).unwrap();
        assert!(udot.iter().all(|x| x.is_finite()));
    }
}
