//! Criterion benchmarks of the multibody core: one du/dt evaluation of the
//! space robot, its mass matrix alone, and du/dt of serial chains of N
//! revolute links on a free base (the cost's growth with N).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::{Body, Joint, Model, ModelBuilder, Parent, Workspace};
use nalgebra::{Isometry3, Vector3};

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

/// A chain of `n` uniform rods on a free-floating box, revolute joints about
/// alternating axes so that the motion is fully three-dimensional.
pub fn chain(n: usize) -> Model {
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
        parent = b
            .add_body(
                rod,
                parent,
                Joint::revolute(format!("joint{i}"), axis)
                    .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
            )
            .unwrap();
    }
    b.build().unwrap()
}

fn chain_scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain/udot");
    for n in [1usize, 2, 4, 8, 16, 32, 64] {
        let model = chain(n);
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
