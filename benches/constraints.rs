//! Criterion benchmarks of the constrained equations: one constrained du/dt
//! of the Whipple bicycle (9 speeds, 6 rolling-constraint rows), the tree
//! du/dt of the same model for the ratio, and one post-step projection.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kane::Workspace;
use kane::constraints::{ConstrainedSystem, ConstraintWorkspace};
use kane::models::bicycle::{WhippleBicycle, WhippleParams};

fn bicycle(c: &mut Criterion) {
    let bike = WhippleBicycle::new(&WhippleParams::default()).unwrap();
    let (model, set) = (bike.model(), bike.constraints());
    // A leaning, steering, rolling state (all constraints satisfied).
    let y = bike.state(4.0, 0.1, 0.05, 0.3, -0.2).unwrap();
    let (q, u) = y.split_at(model.nq());
    let mut cws = ConstraintWorkspace::new(model, set).unwrap();
    let mut udot = vec![0.0; model.nu()];
    c.bench_function("bicycle/constrained_udot", |b| {
        b.iter(|| {
            set.udot(
                model,
                &mut cws,
                black_box(0.0),
                black_box(q),
                black_box(u),
                &mut udot,
            )
            .unwrap();
            black_box(udot[0])
        })
    });
    let mut ws = Workspace::new(model);
    c.bench_function("bicycle/tree_udot", |b| {
        b.iter(|| {
            model
                .udot(
                    &mut ws,
                    black_box(0.0),
                    black_box(q),
                    black_box(u),
                    &mut udot,
                )
                .unwrap();
            black_box(udot[0])
        })
    });
    let system = ConstrainedSystem::new(model, set).unwrap();
    let mut projector = system.projector().unwrap();
    let mut y1 = y.clone();
    c.bench_function("bicycle/projection", |b| {
        b.iter(|| {
            y1.copy_from_slice(&y);
            y1[2] += 1e-9; // a step's worth of drift
            projector.project(0.0, black_box(&mut y1)).unwrap();
            black_box(y1[2])
        })
    });
}

criterion_group!(benches, bicycle);
criterion_main!(benches);
