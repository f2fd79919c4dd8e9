//! Criterion benchmarks of the model-level operations' growth with the number
//! of bodies: building a long chain (the duplicate-name checks and the
//! topology table), and the evaluation of a long prescribed chain with its
//! drive forces (one backward accumulation for all of them). An O(n²) regression in either
//! shows as a hundredfold jump here.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::Workspace;
use kane::models::chain::{chain, prescribed_chain};

fn build(c: &mut Criterion) {
    let mut group = c.benchmark_group("scale/build_chain");
    group.sample_size(10);
    for n in [1_000, 10_000] {
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, &n| {
            b.iter(|| black_box(chain(n).unwrap().num_bodies()))
        });
    }
    group.finish();
}

fn drive_forces(c: &mut Criterion) {
    let mut group = c.benchmark_group("scale/drive_forces");
    for n in [200, 2_000] {
        let model = prescribed_chain(n).unwrap();
        let mut ws = Workspace::new(&model);
        let (q, u) = (model.neutral_q(), vec![0.01; model.nu()]);
        let mut out = model.dynamics(&mut ws, 0.3, &q, &u).unwrap().drive_forces();
        // The evaluation at the state included: it forms the subtree sums
        // the drive forces read.
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let d = model.dynamics(&mut ws, black_box(0.3), &q, &u).unwrap();
                d.drive_forces_into(&mut out).unwrap();
                black_box(out[0].force)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, build, drive_forces);
criterion_main!(benches);
