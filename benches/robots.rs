//! Criterion benchmarks of du/dt for the vendored URDF robots
//! (tests/data/urdf): the Franka Emika Panda, ANYmal C and the UR5, fixed
//! and floating base (the UR5 on a free base is the small arm of 12 speeds
//! on a free-flying base), and the synthetic test tree; zero gravity, zero joint forces, as
//! timed for Pinocchio by scripts/pinocchio/urdf_robots_timing.cpp.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, Workspace};

const ROBOTS: [(&str, &str); 4] = [
    ("panda", "panda/panda.urdf"),
    ("anymal_c", "anymal_c/anymal.urdf"),
    ("ur5", "ur5/ur5.urdf"),
    ("kane_test_tree", "kane_test_tree/kane_test_tree.urdf"),
];

fn load(file: &str, base: Base) -> Model {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    // Rigid-body dynamics as Pinocchio's ABA: damping ignored, the Panda's
    // mimic finger an independent joint.
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    urdf::load_file(path, &options).unwrap().build().unwrap()
}

/// A deterministic state away from every symmetry: joint values and speeds
/// spread over (-1, 1), a unit quaternion not near the identity.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>) {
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
    (q, u)
}

fn robots(c: &mut Criterion) {
    let mut group = c.benchmark_group("robots/udot");
    for (name, file) in ROBOTS {
        for (base, label) in [(Base::Fixed, "fixed"), (Base::Floating, "floating")] {
            let model = load(file, base);
            let (q, u) = state(&model);
            let mut ws = Workspace::new(&model);
            let mut udot = vec![0.0; model.nu()];
            group.bench_function(BenchmarkId::new(name, label), |b| {
                b.iter(|| {
                    model
                        .udot(&mut ws, 0.0, black_box(&q), black_box(&u), &mut udot)
                        .unwrap();
                    black_box(udot[0])
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, robots);
criterion_main!(benches);
