//! Findings of a new user's first programs (issue 15), each with the test
//! that failed on the code before its fix.

use kane::ode::{Integrator, Output, Rk45, Rk45Options, Tolerances};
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
    let y0 = [0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3];
    let mut system = MultibodySystem::new(&model);
    let options = Rk45Options {
        tol: Tolerances {
            rtol: 1e-11,
            atol: 1e-12.into(),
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
