//! Inverse dynamics and the generalized gravity allocate nothing per call
//! once the model and workspace exist: on the space robot (prescribed arms),
//! a URDF robot with gravity, springs and joint forces, and a 2,000-link
//! chain on the articulated-body path (whose workspace has no dense storage,
//! which the inverse dynamics must not ask for).
#![cfg(feature = "urdf")]

use kane::models::floating_tree::{floating_tree, sample_state};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, SpringDamper, UniformGravity, Workspace};
use nalgebra::Vector3;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_in;

/// 100 inverse dynamics and 100 generalized gravity calls on a fresh
/// workspace (the first call included).
fn count(model: &Model, q: &[f64], u: &[f64]) -> usize {
    let udot: Vec<f64> = (0..model.nu()).map(|i| (i as f64).sin()).collect();
    let mut ws = Workspace::new(model);
    allocations_in(|| {
        for i in 0..100 {
            let t = i as f64 * 0.37;
            let id = model.inverse_dynamics(&mut ws, t, q, u, &udot).unwrap();
            std::hint::black_box(id.generalized_forces()[0]);
            std::hint::black_box(id.drive_forces());
            let g = model.generalized_gravity(&mut ws, t, q).unwrap();
            std::hint::black_box(g.generalized_forces()[0]);
        }
    })
}

#[test]
fn inverse_dynamics_of_the_space_robot_allocates_nothing() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let s = Scenario::seed();
    let n = count(robot.model(), &s.initial_q(), &s.initial_u());
    assert_eq!(n, 0, "{n} allocations in 200 calls");
}

#[test]
fn inverse_dynamics_with_force_elements_allocates_nothing() {
    let path = format!(
        "{}/tests/data/urdf/anymal_c/anymal.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let options = UrdfOptions::default()
        .with_base(Base::Floating)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::ViscousDamping);
    let robot = urdf::load_file(path, &options).unwrap();
    let knee = robot.joints().iter().rev().find_map(|j| j.body).unwrap();
    let mut b = robot.into_builder().unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.add_force(SpringDamper {
        joint: knee,
        stiffness: 40.0,
        damping: 0.3,
        rest: 0.2,
    });
    let model = b.build().unwrap();
    let q = model.neutral_q();
    let u = vec![0.3; model.nu()];
    let n = count(&model, &q, &u);
    assert_eq!(n, 0, "{n} allocations in 200 calls");
}

#[test]
fn inverse_dynamics_of_a_long_chain_allocates_nothing() {
    let model = floating_tree(1, 2000).unwrap();
    let (q, u) = sample_state(&model);
    let n = count(&model, &q, &u);
    assert_eq!(
        n, 0,
        "{n} allocations in 200 calls (no dense storage either)"
    );
}
