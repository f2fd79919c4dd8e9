//! Criterion benchmarks of the multibody core: one du/dt evaluation of the
//! space robot, its mass matrix alone, and du/dt of serial chains of N
//! revolute links on a free base (the cost's growth with N).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::Workspace;
use kane::models::chain::chain;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};

fn space_robot(c: &mut Criterion) {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let scenario = Scenario::seed();
    let (q, u) = (scenario.initial_q(), scenario.initial_u());
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    c.bench_function("space_robot/udot", |b| {
        b.iter(|| {
            model
                .udot(
                    &mut ws,
                    black_box(1.3),
                    black_box(&q),
                    black_box(&u),
                    &mut udot,
                )
                .unwrap();
            black_box(udot[0])
        })
    });
    c.bench_function("space_robot/mass_matrix", |b| {
        b.iter(|| {
            let m = model
                .mass_matrix(&mut ws, black_box(1.3), black_box(&q))
                .unwrap();
            black_box(m[(0, 0)])
        })
    });
}

fn chain_scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain/udot");
    for n in [1usize, 2, 4, 8, 16, 32, 64] {
        let model = chain(n).unwrap();
        let mut ws = Workspace::new(&model);
        let mut q = model.neutral_q();
        for (i, qi) in q.iter_mut().enumerate().skip(7) {
            *qi = 0.1 * (i as f64).sin();
        }
        let u: Vec<f64> = (0..model.nu()).map(|i| 0.2 * (i as f64).cos()).collect();
        let mut udot = vec![0.0; model.nu()];
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                model
                    .udot(&mut ws, 0.0, black_box(&q), black_box(&u), &mut udot)
                    .unwrap();
                black_box(udot[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, space_robot, chain_scaling);
criterion_main!(benches);
