//! Criterion benchmarks of the seed scenario end to end: 0 to 300 s of the
//! space robot, RK45 at the seed's tolerances (1e-8 / 1e-10) and RK4 at
//! dt = 0.01 s, output every 0.5 s with diagnostics.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kane::models::space_robot::{
    Method, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams,
};

fn seed_scenario(c: &mut Criterion) {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let scenario = Scenario::seed();
    let mut group = c.benchmark_group("seed_scenario");
    group.sample_size(10);
    for (name, method) in [
        (
            "rk45_1e-8",
            Method::Rk45 {
                rtol: 1e-8,
                atol: 1e-10,
            },
        ),
        ("rk4_dt_0.01", Method::Rk4 { dt: 0.01 }),
    ] {
        let options = SimulationOptions {
            method,
            ..SimulationOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let tr = robot.simulate(&scenario, black_box(&options)).unwrap();
                black_box(tr.samples.len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, seed_scenario);
criterion_main!(benches);
