//! Every bad input gives its typed error, naming the body, joint, speed or
//! index at fault.

use approx::assert_relative_eq;
use kane::motion::{FnMotion, MotionSample, Sinusoid};
use kane::{
    Body, BuildError, EvalError, ForwardDynamics, InertiaDefect, Joint, Model, ModelBuilder,
    Parent, UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Matrix3, Quaternion, UnitQuaternion, Vector3};

#[path = "../common/mod.rs"]
mod common;
use common::Rng;

/// Free base with a revolute arm and a spherical link: q = 7 + 1 + 4 = 12,
/// u = 6 + 1 + 3 = 10.
fn test_model() -> Model {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 2.0, Vector3::new(0.4, 0.3, 0.2)).unwrap(),
            Parent::Ground,
            Joint::free("float"),
        )
        .unwrap();
    let arm = b
        .add_body(
            Body::slender_rod("arm", 0.5, 0.8, Vector3::x())
                .unwrap()
                .with_center_of_mass(Vector3::new(0.4, 0.0, 0.0))
                .unwrap(),
            base,
            Joint::revolute("shoulder", Vector3::z())
                .with_parent_placement(Isometry3::translation(0.2, 0.0, 0.0)),
        )
        .unwrap();
    b.add_body(
        Body::sphere("hand", 0.3, 0.05)
            .unwrap()
            .with_center_of_mass(Vector3::new(0.1, 0.0, 0.0))
            .unwrap(),
        arm,
        Joint::spherical("wrist").with_parent_placement(Isometry3::translation(0.8, 0.0, 0.0)),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.build().unwrap()
}

fn good_state() -> (Vec<f64>, Vec<f64>) {
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
    let q1 = UnitQuaternion::from_euler_angles(-0.5, 0.4, 0.1);
    let (a, b) = (q0.quaternion(), q1.quaternion());
    let q = vec![0.1, -0.2, 0.3, a.w, a.i, a.j, a.k, 0.4, b.w, b.i, b.j, b.k];
    let u = vec![0.5, -0.1, 0.2, 0.3, -0.4, 0.6, 1.1, -0.7, 0.2, 0.9];
    (q, u)
}

mod bodies;
mod building;
mod indices_and_quaternions;
mod inertia_checks;
mod states;
