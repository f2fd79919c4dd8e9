//! Criterion benchmarks of the exact derivatives of the dynamics
//! (`Model::inverse_dynamics_derivatives`, `Model::udot_derivatives`) on the
//! Franka Emika Panda, UR5 and ANYmal C (tests/data/urdf), fixed and floating base,
//! with g = (0, 0, −9.81), and on the 64-link chain of
//! `kane::models::floating_tree(1, 64)` with the same gravity; beside them `Model::udot` and
//! `Model::inverse_dynamics` on the same models (Pinocchio's
//! `computeABADerivatives` is timed on the same models by
//! scripts/pinocchio/aba_derivatives_timing.cpp;
//! scripts/pinocchio/aba_derivatives_ratio.py runs both in one round and
//! prints the ratios); and Radau5's exact state Jacobian against
//! its finite-difference one on the Panda.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::models::floating_tree::{BASE_SIDE, LINK_LENGTH, floating_tree, sample_state};
use kane::ode::OdeSystem;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{
    Body, DynamicsDerivatives, JacobianMethod, Joint, Model, ModelBuilder, MultibodySystem, Parent,
    UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Vector3};

fn load(file: &str, base: Base) -> Model {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let mut b = urdf::load_file(path, &options)
        .unwrap()
        .into_builder()
        .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    b.build().unwrap()
}

/// A state away from the neutral one.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let nu = model.nu();
    let mut q = model.neutral_q();
    let xi: Vec<f64> = (0..nu)
        .map(|i| 0.4 * (1.7 * i as f64 + 0.3).sin())
        .collect();
    model.retract(&mut q, &xi).unwrap();
    let u = (0..nu)
        .map(|i| 0.9 * (2.3 * i as f64 + 1.1).cos())
        .collect();
    let udot = (0..nu).map(|i| (0.7 * i as f64 - 0.4).sin()).collect();
    (q, u, udot)
}

/// The 64-link chain of `floating_tree(1, 64)` with g = (0, 0, −9.81) (the
/// function returns a built model, so the chain is rebuilt here as
/// benches/inverse_dynamics.rs does; checked to have the same mass matrix).
fn chain() -> Model {
    let mut b = ModelBuilder::new();
    let mut parent = b
        .add_body(
            Body::cuboid("base", 5.0, Vector3::repeat(BASE_SIDE)).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    let axes = [Vector3::z(), Vector3::y(), Vector3::x()];
    for i in 0..64 {
        let placement = if i == 0 {
            Isometry3::translation(BASE_SIDE / 2.0, 0.0, 0.0)
        } else {
            Isometry3::translation(LINK_LENGTH, 0.0, 0.0)
        };
        let link = Body::solid_cylinder(format!("link0_{i}"), 1.0, 0.02, LINK_LENGTH, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(LINK_LENGTH / 2.0, 0.0, 0.0))
            .unwrap();
        parent = b
            .add_body(
                link,
                parent,
                Joint::revolute(format!("joint0_{i}"), axes[i % 3])
                    .with_parent_placement(placement),
            )
            .unwrap();
    }
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, 0.0, -9.81),
    });
    let model = b.build().unwrap();
    let reference = floating_tree(1, 64).unwrap();
    let (q, _) = sample_state(&reference);
    let (mut wa, mut wb) = (Workspace::new(&model), Workspace::new(&reference));
    assert_eq!(
        model.mass_matrix(&mut wa, 0.0, &q).unwrap(),
        reference.mass_matrix(&mut wb, 0.0, &q).unwrap(),
        "the bench's chain is floating_tree(1, 64)"
    );
    model
}

fn models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for (name, file) in [
        ("panda", "panda/panda.urdf"),
        ("ur5", "ur5/ur5.urdf"),
        ("anymal_c", "anymal_c/anymal.urdf"),
    ] {
        for (label, base) in [("fixed", Base::Fixed), ("floating", Base::Floating)] {
            out.push((format!("{name}_{label}"), load(file, base)));
        }
    }
    out.push(("chain64".to_owned(), chain()));
    out
}

fn derivatives(c: &mut Criterion) {
    let mut group = c.benchmark_group("derivatives");
    for (name, model) in models() {
        let (q, u, udot) = if name == "chain64" {
            let (q, u) = sample_state(&model);
            let a = vec![0.1; model.nu()];
            (q, u, a)
        } else {
            state(&model)
        };
        let mut ws = Workspace::new(&model);
        let mut d = DynamicsDerivatives::new(&model);
        let mut out = vec![0.0; model.nu()];
        group.bench_function(BenchmarkId::new("udot", &name), |b| {
            b.iter(|| {
                model
                    .udot(&mut ws, 0.0, black_box(&q), &u, &mut out)
                    .unwrap()
            })
        });
        group.bench_function(BenchmarkId::new("inverse_dynamics", &name), |b| {
            b.iter(|| {
                let id = model
                    .inverse_dynamics(&mut ws, 0.0, black_box(&q), &u, &udot)
                    .unwrap();
                black_box(id.generalized_forces()[0]);
            })
        });
        group.bench_function(
            BenchmarkId::new("inverse_dynamics_derivatives", &name),
            |b| {
                b.iter(|| {
                    model
                        .inverse_dynamics_derivatives(
                            &mut ws,
                            &mut d,
                            0.0,
                            black_box(&q),
                            &u,
                            &udot,
                        )
                        .unwrap()
                })
            },
        );
        group.bench_function(BenchmarkId::new("udot_derivatives", &name), |b| {
            b.iter(|| {
                model
                    .udot_derivatives(&mut ws, &mut d, 0.0, black_box(&q), &u)
                    .unwrap()
            })
        });
    }
    group.finish();
}

fn state_jacobian(c: &mut Criterion) {
    let model = load("panda/panda.urdf", Base::Floating);
    let (q, u, _) = state(&model);
    let y: Vec<f64> = q.iter().chain(&u).copied().collect();
    let n = y.len();
    let mut group = c.benchmark_group("state_jacobian");
    for (label, method) in [
        ("exact", JacobianMethod::Exact),
        ("finite_difference", JacobianMethod::FiniteDifference),
    ] {
        let mut system = MultibodySystem::new(&model).with_jacobian(method);
        let mut f = vec![0.0; n];
        system.rhs(0.0, &y, &mut f).unwrap();
        let mut jac = vec![0.0; n * n];
        let mut work = vec![0.0; kane::ode::finite_difference_work_len(n).unwrap()];
        kane::ode::init_finite_difference_work(&mut work, &vec![1e-9; n]).unwrap();
        group.bench_function(BenchmarkId::new(label, "panda_floating"), |b| {
            b.iter(|| {
                system
                    .jacobian(0.0, black_box(&y), &f, &mut jac, &mut work)
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, derivatives, state_jacobian);
criterion_main!(benches);
