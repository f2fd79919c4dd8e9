//! How du/dt scales with the model: the issue-11 models of
//! `kane::models::floating_tree` (a free base carrying a chain of N links,
//! N = 1 ... 1024, and a base with 4 limbs of 6 links), on the automatic
//! path and on each of the two paths (for the crossover, up to N = 64). The
//! same models are timed in Pinocchio by `scripts/pinocchio/chains_aba.cpp`;
//! `scaling/long_chain` times one du/dt of chains of 2,000 and 100,000 links.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::models::floating_tree::{floating_tree, sample_state};
use kane::{ForwardDynamics, Model, Workspace};

fn bench_udot(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: &str,
    model: &Model,
) {
    let (q, u) = sample_state(model);
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    group.bench_function(BenchmarkId::from_parameter(id), |b| {
        b.iter(|| {
            model
                .udot(&mut ws, 0.0, black_box(&q), black_box(&u), &mut udot)
                .unwrap();
            black_box(udot[0])
        })
    });
}

fn models(max_links: usize) -> Vec<(String, Model)> {
    let mut out: Vec<(String, Model)> = (0..)
        .map(|p| 1usize << p)
        .take_while(|&n| n <= max_links)
        .map(|n| (n.to_string(), floating_tree(1, n).unwrap()))
        .collect();
    out.push(("tree4x6".into(), floating_tree(4, 6).unwrap()));
    out
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling/udot");
    for (id, model) in models(1024) {
        bench_udot(&mut group, &id, &model);
    }
    group.finish();
    for (name, method) in [
        ("scaling/mass_matrix", ForwardDynamics::MassMatrix),
        ("scaling/articulated_body", ForwardDynamics::ArticulatedBody),
    ] {
        let mut group = c.benchmark_group(name);
        for (id, model) in models(64) {
            bench_udot(&mut group, &id, &model.with_forward_dynamics(method));
        }
        group.finish();
    }
}

/// One du/dt of very long chains (the articulated-body path; the mass matrix
/// of the 100,000-link chain would not fit in memory).
fn long_chains(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling/long_chain");
    group.sample_size(10);
    for n in [2_000usize, 100_000] {
        bench_udot(&mut group, &n.to_string(), &floating_tree(1, n).unwrap());
    }
    group.finish();
}

criterion_group!(benches, scaling, long_chains);
criterion_main!(benches);
