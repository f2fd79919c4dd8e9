//! Criterion benchmarks of inverse dynamics (`Model::inverse_dynamics`, the
//! recursive Newton-Euler algorithm) on the Franka Emika Panda and ANYmal C
//! (tests/data/urdf), fixed and floating base, and the 64-link chain of
//! `kane::models::floating_tree(1, 64)`, each with zero gravity and with
//! g = (0, 0, −9.81); and of the generalized gravity on the same models.
//! Pinocchio's `rnea` is timed on the same models by
//! scripts/pinocchio/rnea_timing.cpp; scripts/pinocchio/rnea_ratio.py runs
//! both in one round and prints the ratios.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::models::floating_tree::{BASE_SIDE, LINK_LENGTH, floating_tree, sample_state};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace};
use nalgebra::{Isometry3, Vector3};

const ROBOTS: [(&str, &str); 2] = [
    ("panda", "panda/panda.urdf"),
    ("anymal_c", "anymal_c/anymal.urdf"),
];

fn with_gravity(mut b: ModelBuilder, gz: f64) -> Model {
    if gz != 0.0 {
        b.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, 0.0, gz),
        });
    }
    b.build().unwrap()
}

fn load(file: &str, base: Base, gz: f64) -> Model {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    // Rigid-body dynamics as Pinocchio's: damping ignored, the Panda's mimic
    // finger an independent joint.
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let b = urdf::load_file(path, &options)
        .unwrap()
        .into_builder()
        .unwrap();
    with_gravity(b, gz)
}

/// The 64-link chain of `floating_tree(1, 64)`, rebuilt here so that gravity
/// can be added (the function returns a built model); checked at set-up to
/// give the same inverse dynamics as `floating_tree(1, 64)` without gravity.
fn chain(gz: f64) -> Model {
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
    with_gravity(b, gz)
}

fn check_chain() {
    let (a, b) = (chain(0.0), floating_tree(1, 64).unwrap());
    let (q, u) = sample_state(&a);
    let acc = udot(&a);
    let (mut wa, mut wb) = (Workspace::new(&a), Workspace::new(&b));
    let ta = a
        .inverse_dynamics(&mut wa, 0.0, &q, &u, &acc)
        .unwrap()
        .generalized_forces()
        .to_vec();
    let tb = b
        .inverse_dynamics(&mut wb, 0.0, &q, &u, &acc)
        .unwrap()
        .generalized_forces()
        .to_vec();
    assert_eq!(ta, tb, "the bench's chain is floating_tree(1, 64)");
}

/// A deterministic state away from every symmetry, as benches/robots.rs.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = (0..model.nq()).map(|i| ((i as f64) * 0.7).sin()).collect();
    // The root joint of a fixed base is fixed (no coordinates): only a free
    // one (7 coordinates, the quaternion last) is set.
    let root = model
        .joint_id(urdf::ROOT_JOINT)
        .and_then(|j| model.q_range(j).ok());
    if let Some(r) = root.filter(|r| r.len() == 7) {
        let quat = [0.5, -0.3, 0.7, 0.4];
        let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[r.start + 3 + k] = quat[k] / n;
        }
    }
    let u = (0..model.nu())
        .map(|i| ((i as f64) * 1.3 + 0.2).cos())
        .collect();
    (q, u, udot(model))
}

fn udot(model: &Model) -> Vec<f64> {
    (0..model.nu())
        .map(|i| 0.3 * (0.9 * i as f64).sin())
        .collect()
}

/// (id, model, q, u, du/dt) of every benchmark.
type Case = (String, Model, Vec<f64>, Vec<f64>, Vec<f64>);

fn models() -> Vec<Case> {
    let mut out = Vec::new();
    for gz in [0.0, -9.81] {
        let g = if gz == 0.0 { "g0" } else { "g9.81" };
        for (name, file) in ROBOTS {
            for (base, label) in [(Base::Fixed, "fixed"), (Base::Floating, "floating")] {
                let model = load(file, base, gz);
                let (q, u, a) = state(&model);
                out.push((format!("{name}_{label}/{g}"), model, q, u, a));
            }
        }
        let model = chain(gz);
        let (q, u) = sample_state(&model);
        let a = udot(&model);
        out.push((format!("chain64/{g}"), model, q, u, a));
    }
    out
}

fn inverse_dynamics(c: &mut Criterion) {
    check_chain();
    let all = models();
    let mut group = c.benchmark_group("inverse_dynamics");
    for (id, model, q, u, a) in &all {
        let mut ws = Workspace::new(model);
        group.bench_function(BenchmarkId::from_parameter(id), |b| {
            b.iter(|| {
                let r = model
                    .inverse_dynamics(&mut ws, 0.0, black_box(q), black_box(u), black_box(a))
                    .unwrap();
                black_box(r.generalized_forces()[0])
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("generalized_gravity");
    for (id, model, q, ..) in all.iter().filter(|m| m.0.ends_with("g9.81")) {
        let mut ws = Workspace::new(model);
        group.bench_function(BenchmarkId::from_parameter(id), |b| {
            b.iter(|| {
                let r = model
                    .generalized_gravity(&mut ws, 0.0, black_box(q))
                    .unwrap();
                black_box(r.generalized_forces()[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, inverse_dynamics);
criterion_main!(benches);
