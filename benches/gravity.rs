//! Criterion benchmark of one du/dt of the space robot in central gravity
//! with gravity-gradient torques (and with J2), beside the same robot
//! without force elements, so that the cost of the field is one ratio
//! measured in one run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kane::gravity::{CentralGravity, J2};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::{Model, Workspace};

fn udot(c: &mut Criterion, name: &str, model: &Model) {
    let scenario = Scenario::orbit(kane::gravity::EARTH_MU).unwrap();
    let (q, u) = (scenario.initial_q(), scenario.initial_u());
    let mut ws = Workspace::new(model);
    let mut udot = vec![0.0; model.nu()];
    c.bench_function(name, |b| {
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
}

fn gravity(c: &mut Criterion) {
    let params = SpaceRobotParams::default();
    let plain = SpaceRobot::new(&params).unwrap();
    let gradient = SpaceRobot::with_force_elements(&params, |b, _| {
        b.add_force(CentralGravity::earth());
        Ok(())
    })
    .unwrap();
    let j2 = SpaceRobot::with_force_elements(&params, |b, _| {
        b.add_force(CentralGravity::earth().with_j2(J2::earth()));
        Ok(())
    })
    .unwrap();
    udot(c, "space_robot_orbit/udot_no_forces", plain.model());
    udot(
        c,
        "space_robot_orbit/udot_central_gravity_gradient",
        gradient.model(),
    );
    udot(
        c,
        "space_robot_orbit/udot_central_gravity_gradient_j2",
        j2.model(),
    );
}

criterion_group!(benches, gravity);
criterion_main!(benches);
