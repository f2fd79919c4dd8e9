//! The exact derivatives allocate nothing per call once the model, the
//! workspace and the derivative buffers exist (the first call included): on
//! a URDF robot with a floating base, gravity, joint damping and a spring,
//! on a floating tree on the articulated-body path, on a tree with a
//! prescribed joint (the time column, available or not), and in
//! `MultibodySystem`'s exact state Jacobian.
#![cfg(feature = "urdf")]

use kane::models::floating_tree::{floating_tree, sample_state};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{DynamicsDerivatives, Model, SpringDamper, UniformGravity, Workspace};
use nalgebra::Vector3;

#[allow(dead_code)]
#[path = "derivatives_tree/mod.rs"]
mod derivatives_tree;

#[path = "common/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations_in;

/// 50 calls of each derivative function on fresh buffers.
fn count(model: &Model, q: &[f64], u: &[f64]) -> usize {
    let udot: Vec<f64> = (0..model.nu()).map(|i| (i as f64).sin()).collect();
    let mut ws = Workspace::new(model);
    let mut d = DynamicsDerivatives::new(model);
    allocations_in(|| {
        for i in 0..50 {
            let t = i as f64 * 0.37;
            model
                .inverse_dynamics_derivatives(&mut ws, &mut d, t, q, u, &udot)
                .unwrap();
            std::hint::black_box(d.tau_wrt_q()[(0, 0)]);
            model.udot_derivatives(&mut ws, &mut d, t, q, u).unwrap();
            std::hint::black_box(d.udot_wrt_q()[(0, 0)]);
        }
    })
}

#[test]
fn derivatives_with_force_elements_allocate_nothing() {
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
    assert_eq!(n, 0, "{n} allocations in 100 calls");
}

#[test]
fn the_time_column_allocates_nothing_available_or_not() {
    use kane::motion::{FnMotion, MotionSample};
    let model = derivatives_tree::tree(true);
    let (q, u, _) = derivatives_tree::state(&model);
    let n = count(&model, &q, &u);
    assert_eq!(n, 0, "{n} allocations in 100 calls");
    let (mut ws, mut d) = (Workspace::new(&model), DynamicsDerivatives::new(&model));
    let n = allocations_in(|| {
        for i in 0..50 {
            let t = i as f64 * 0.37;
            model.udot_derivatives(&mut ws, &mut d, t, &q, &u).unwrap();
            std::hint::black_box(d.udot_wrt_t().unwrap()[0] + d.tau_wrt_t().unwrap()[0]);
        }
    });
    assert_eq!(n, 0, "{n} allocations in 50 calls and reads");
    // The same tree with a prescribed motion without jerk: the column is
    // marked unavailable without forming the error (that is the accessor's
    // work, at the user's request).
    let mut b = derivatives_tree::tree_builder(true);
    b.add_body(
        derivatives_tree::body(
            "flap",
            0.2,
            [0.1, 0.0, 0.0],
            [0.001, 0.002, 0.002, 0.0, 0.0, 0.0],
        ),
        kane::Parent::Ground,
        kane::Joint::revolute("flap", Vector3::z()).prescribed(FnMotion::new(|t: f64| {
            MotionSample {
                position: t,
                velocity: 1.0,
                acceleration: 0.0,
            }
        })),
    )
    .unwrap();
    let model = b.build().unwrap();
    let n = count(&model, &q, &u);
    assert_eq!(n, 0, "{n} allocations in 100 calls");
    let mut ws = Workspace::new(&model);
    let mut d = DynamicsDerivatives::new(&model);
    model
        .udot_derivatives(&mut ws, &mut d, 0.3, &q, &u)
        .unwrap();
    assert!(d.udot_wrt_t().is_err());
}

#[test]
fn derivatives_on_the_articulated_body_path_allocate_nothing() {
    let model = floating_tree(2, 12).unwrap();
    let (q, u) = sample_state(&model);
    let n = count(&model, &q, &u);
    assert_eq!(n, 0, "{n} allocations in 100 calls");
}

#[test]
fn the_exact_state_jacobian_allocates_nothing() {
    use kane::ode::OdeSystem;
    use kane::{JacobianMethod, MultibodySystem};
    let model = floating_tree(2, 3).unwrap();
    let (q, u) = sample_state(&model);
    let y: Vec<f64> = q.iter().chain(&u).copied().collect();
    let n = y.len();
    let mut system = MultibodySystem::new(&model).with_jacobian(JacobianMethod::Exact);
    let (mut f, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
    let count = allocations_in(|| {
        for _ in 0..50 {
            system.rhs(0.0, &y, &mut f).unwrap();
            system.jacobian(0.0, &y, &f, &mut jac, &mut []).unwrap();
        }
    });
    assert_eq!(count, 0, "{count} allocations in 50 Jacobians");
}
