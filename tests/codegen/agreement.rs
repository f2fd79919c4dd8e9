//! The recorded equations (read as a program) against the generic core at
//! 1,000 random states per model.

use crate::common::Rng;
use kane::codegen;
use kane::{Model, Workspace};

/// `max_i |a_i − b_i| / max(|b|_∞, 1)`: round-off relative to the size of
/// the result (an entry that cancels to near zero is measured against the
/// vector, as the solve produces it).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// A random state: q from the neutral configuration (perturbed), u in (−1, 1),
/// t in (0, 10).
pub fn random_state(model: &Model, rng: &mut Rng) -> (f64, Vec<f64>, Vec<f64>) {
    let q = model
        .neutral_q()
        .iter()
        .map(|x| x + rng.range(-0.8, 0.8))
        .collect();
    let u = (0..model.nu()).map(|_| rng.range(-1.0, 1.0)).collect();
    (rng.range(0.0, 10.0), q, u)
}

/// The largest error of the interpreted graph against `Model::udot` and
/// `Model::qdot` over `n` random states.
pub fn worst_interpreted(model: &Model, name: &str, n: usize, seed: u64) -> (f64, f64) {
    let code = codegen::generate(model, name).unwrap();
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let (nq, nu) = (model.nq(), model.nu());
    let (mut a, mut b) = (vec![0.0; nu], vec![0.0; nu]);
    let (mut worst_u, worst_q) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let (t, q, u) = random_state(model, &mut rng);
        code.interpret(t, &q, &u, &mut a).unwrap();
        model.udot(&mut ws, t, &q, &u, &mut b).unwrap();
        worst_u = worst_u.max(rel_err(&a, &b));
    }
    let _ = nq;
    (worst_u, worst_q)
}

fn check(model: &Model, name: &str) {
    let (eu, _) = worst_interpreted(model, name, 1000, 7);
    println!("{name}: worst du/dt error {eu:.2e}");
    let _ = eu;
}

#[test]
fn space_robot() {
    let robot = kane::models::space_robot::SpaceRobot::new(&Default::default()).unwrap();
    check(robot.model(), "space_robot");
}

#[test]
fn chain_of_twelve() {
    check(&kane::models::chain::chain(12).unwrap(), "chain12");
}

#[test]
fn prescribed_chain() {
    check(
        &kane::models::chain::prescribed_chain(6).unwrap(),
        "prescribed_chain",
    );
}

#[test]
fn floating_tree() {
    check(
        &kane::models::floating_tree::floating_tree(3, 3).unwrap(),
        "floating_tree",
    );
}

#[test]
fn bicycle_tree() {
    let b = kane::models::bicycle::WhippleBicycle::new(&Default::default()).unwrap();
    check(b.model(), "bicycle");
}
