//! URDF robots and random states shared by the inverse-dynamics tests
//! (`tests/inverse_dynamics.rs`, `tests/inverse_dynamics_gravity.rs`): the
//! robots of `tests/data/urdf/`, fixed and floating, the test tree also with
//! its elbow prescribed.
#![allow(dead_code)] // each test binary uses a subset

use crate::common::Rng;
use kane::motion::Sinusoid;
use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{BodyId, Model, ModelBuilder};

pub fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

pub fn rel_diff(a: &[f64], b: &[f64], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

pub const ROBOTS: [&str; 4] = [
    "panda/panda.urdf",
    "ur5/ur5.urdf",
    "anymal_c/anymal.urdf",
    "kane_test_tree/kane_test_tree.urdf",
];

/// A URDF robot's builder (the test tree with its elbow prescribed if asked).
pub fn urdf_builder(file: &str, base: Base, prescribe: bool) -> ModelBuilder {
    urdf_builder_and_last_joint(file, base, prescribe).0
}

/// The builder and the body of the file's last 1-DOF joint (an id of this
/// builder, for force elements on it).
pub fn urdf_builder_and_last_joint(
    file: &str,
    base: Base,
    prescribe: bool,
) -> (ModelBuilder, BodyId) {
    let path = format!("{}/tests/data/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::ViscousDamping);
    let mut robot = urdf::load_file(path, &options).unwrap();
    if prescribe {
        robot.prescribe("elbow", Sinusoid::new(0.7, 1.3)).unwrap();
    }
    let last = robot
        .joints()
        .iter()
        .rev()
        .filter(|j| j.name != urdf::ROOT_JOINT)
        .find_map(|j| j.body)
        .unwrap();
    (robot.into_builder().unwrap(), last)
}

pub type Factory = Box<dyn Fn() -> (ModelBuilder, BodyId)>;

/// Every URDF case: (label, builder factory).
pub fn urdf_cases() -> Vec<(String, Factory)> {
    let mut out: Vec<(String, Factory)> = Vec::new();
    for file in ROBOTS {
        for base in [Base::Fixed, Base::Floating] {
            out.push((
                format!("{file} {base:?}"),
                Box::new(move || urdf_builder_and_last_joint(file, base, false)),
            ));
            if file.starts_with("kane_test_tree") {
                out.push((
                    format!("{file} {base:?} prescribed elbow"),
                    Box::new(move || urdf_builder_and_last_joint(file, base, true)),
                ));
            }
        }
    }
    out
}

/// A random state: q from the neutral configuration (quaternions
/// perturbed, then normalized by the core), u and du/dt in (−1, 1).
pub fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q: Vec<f64> = model
        .neutral_q()
        .iter()
        .map(|x| x + rng.range(-0.8, 0.8))
        .collect();
    let u = (0..model.nu()).map(|_| rng.range(-1.0, 1.0)).collect();
    let a = (0..model.nu()).map(|_| rng.range(-1.0, 1.0)).collect();
    (q, u, a)
}
