//! Criterion benchmarks of the model-level operations' growth with the number
//! of bodies: building a long chain (the duplicate-name checks and the
//! topology table), and the evaluation of a long prescribed chain with its
//! drive forces (one backward accumulation for all of them). An O(n²) regression in either
//! shows as a hundredfold jump here.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::motion::Sinusoid;
use kane::{Body, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{Isometry3, Vector3};

/// A free box carrying a chain of `n` rods; the links' joints are
/// prescribed when `prescribed`.
fn chain(n: usize, prescribed: bool) -> Model {
    let mut b = ModelBuilder::new();
    let mut parent = b
        .add_body(
            Body::cuboid("base", 10.0, Vector3::new(1.0, 0.8, 0.6)).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    for i in 0..n {
        let rod = Body::slender_rod(format!("link{i}"), 1.0, 0.5, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.25, 0.0, 0.0))
            .unwrap();
        let axis = if i % 2 == 0 {
            Vector3::z()
        } else {
            Vector3::y()
        };
        let mut joint = Joint::revolute(format!("joint{i}"), axis)
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0));
        if prescribed {
            joint = joint.prescribed(Sinusoid::new(0.2, 0.5 + 1e-3 * i as f64));
        }
        parent = b.add_body(rod, parent, joint).unwrap();
    }
    b.build().unwrap()
}

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("scale/build_chain");
    group.sample_size(10);
    for n in [1_000, 10_000] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| black_box(chain(n, false).num_bodies()))
        });
    }
    group.finish();
}

fn drive_forces(c: &mut Criterion) {
    let mut group = c.benchmark_group("scale/drive_forces");
    for n in [200, 2_000] {
        let model = chain(n, true);
        let mut ws = Workspace::new(&model);
        let (q, u) = (model.neutral_q(), vec![0.01; model.nu()]);
        let mut out = vec![(model.body_ids().next().unwrap(), 0.0); model.num_prescribed()];
        // The evaluation at the state included: it forms the subtree sums
        // the drive forces read.
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let d = model.dynamics(&mut ws, black_box(0.3), &q, &u).unwrap();
                d.drive_forces(&mut out).unwrap();
                black_box(out[0].1)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, build, drive_forces);
criterion_main!(benches);
