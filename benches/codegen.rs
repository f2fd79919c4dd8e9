//! Criterion benchmarks of the code generator (`kane::codegen`): du/dt from
//! the generated Rust beside the generic core's on the same models and
//! states (the space robot, the Panda as `benches/robots.rs` times it,
//! a 12-link chain), and the time to generate code (space robot, bicycle,
//! Panda, Talos with 50 speeds).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use kane::codegen::{self, GeneratedEquations};
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotEquations, SpaceRobotParams};
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, Workspace};

#[allow(dead_code)] // the constants the bench does not read
#[path = "../tests/codegen/generated/chain12.rs"]
mod chain12;
#[allow(dead_code)]
#[path = "../tests/codegen/generated/panda.rs"]
mod panda;

fn urdf_model(file: &str, base: Base) -> Model {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    urdf::load_file(path, &options).unwrap().build().unwrap()
}

/// A deterministic state away from every symmetry (as `benches/robots.rs`).
fn state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = model
        .neutral_q()
        .iter()
        .enumerate()
        .map(|(i, x)| x + ((i as f64) * 0.7).sin() * 0.5)
        .collect();
    let u = (0..model.nu())
        .map(|i| ((i as f64) * 1.3 + 0.2).cos())
        .collect();
    (q, u)
}

/// Generated (raw kernel and checked entry point) and generic du/dt.
fn pair(
    c: &mut Criterion,
    name: &str,
    model: &Model,
    eq: &dyn GeneratedEquations,
    q: &[f64],
    u: &[f64],
) {
    let mut group = c.benchmark_group(format!("codegen/{name}"));
    let mut udot = vec![0.0; model.nu()];
    group.bench_function("generated", |b| {
        b.iter(|| {
            eq.udot_unchecked(0.3, black_box(q), black_box(u), &mut udot)
                .unwrap();
            black_box(udot[0])
        })
    });
    group.bench_function("generated_checked", |b| {
        b.iter(|| {
            eq.udot(0.3, black_box(q), black_box(u), &mut udot).unwrap();
            black_box(udot[0])
        })
    });
    let mut ws = Workspace::new(model);
    group.bench_function("generic", |b| {
        b.iter(|| {
            model
                .udot(&mut ws, 0.3, black_box(q), black_box(u), &mut udot)
                .unwrap();
            black_box(udot[0])
        })
    });
    group.finish();
}

fn udot(c: &mut Criterion) {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let s = Scenario::seed();
    let (q, u) = (s.initial_q(), s.initial_u());
    pair(
        c,
        "space_robot",
        robot.model(),
        &SpaceRobotEquations,
        &q,
        &u,
    );
    let panda_model = urdf_model("panda/panda.urdf", Base::Fixed);
    let (q, u) = state(&panda_model);
    pair(c, "panda", &panda_model, &panda::PandaEquations, &q, &u);
    let chain = kane::models::chain::chain(12).unwrap();
    let (q, u) = state(&chain);
    pair(c, "chain12", &chain, &chain12::Chain12Equations, &q, &u);
}

fn generation(c: &mut Criterion) {
    let mut group = c.benchmark_group("codegen/generate");
    group.sample_size(10);
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let bicycle = kane::models::bicycle::WhippleBicycle::new(&Default::default()).unwrap();
    let models = [
        ("space_robot", robot.model().clone()),
        ("bicycle", bicycle.model().clone()),
        ("panda", urdf_model("panda/panda.urdf", Base::Fixed)),
        (
            "talos",
            urdf_model(
                "example-robot-data/talos_data__talos_full_v2.urdf",
                Base::Floating,
            ),
        ),
    ];
    for (name, model) in &models {
        group.bench_function(*name, |b| {
            b.iter(|| {
                let code = codegen::generate(black_box(model), "model").unwrap();
                black_box(code.rust("kane").len() + code.c_source().len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, udot, generation);
criterion_main!(benches);
