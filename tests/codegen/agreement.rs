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

fn inf(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The backward error of `a` as a solution of the generic core's Kane's
/// equations at `(t, q, u)`: `|F + F*(a)|_∞ / (|F|_∞ + |M|_∞ |a|_∞ + |C|_∞)`.
/// Round-off of the same terms evaluated twice leaves a few ulps; a wrong
/// term leaves a residual of its own size. Unlike the difference of two
/// solutions, it does not grow with the condition number of M.
pub fn backward_error(
    model: &Model,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    u: &[f64],
    a: &[f64],
) -> f64 {
    let nu = model.nu();
    let dynamics = model.dynamics(ws, t, q, u).unwrap();
    let f = dynamics.generalized_active_forces().to_vec();
    let (mut fstar, mut bias) = (vec![0.0; nu], vec![0.0; nu]);
    dynamics.generalized_inertia_forces(a, &mut fstar).unwrap();
    dynamics
        .generalized_inertia_forces(&vec![0.0; nu], &mut bias)
        .unwrap();
    let m = dynamics.mass_matrix();
    let m_norm = (0..nu)
        .map(|r| (0..nu).map(|c| m[(r, c)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let residual: Vec<f64> = f.iter().zip(&fstar).map(|(x, y)| x + y).collect();
    inf(&residual) / (inf(&f) + m_norm * inf(a) + inf(&bias)).max(f64::MIN_POSITIVE)
}

/// Over `n` random states: the largest difference of the interpreted graph
/// from `Model::udot` (relative, `rel_err`) and its largest backward error.
pub fn worst_interpreted(model: &Model, name: &str, n: usize, seed: u64) -> (f64, f64) {
    let code = codegen::generate(model, name).unwrap();
    let mut ws = Workspace::new(model);
    let mut rng = Rng(seed);
    let nu = model.nu();
    let (mut a, mut b) = (vec![0.0; nu], vec![0.0; nu]);
    let (mut forward, mut backward) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let (t, q, u) = random_state(model, &mut rng);
        code.interpret(t, &q, &u, &mut a).unwrap();
        model.udot(&mut ws, t, &q, &u, &mut b).unwrap();
        forward = forward.max(rel_err(&a, &b));
        backward = backward.max(backward_error(model, &mut ws, t, &q, &u, &a));
    }
    (forward, backward)
}

/// The recorded equations solve the core's equations to round-off.
fn check(model: &Model, name: &str) {
    let (forward, backward) = worst_interpreted(model, name, 1000, 7);
    println!("{name}: du/dt {forward:.2e} from the core's, backward error {backward:.2e}");
    assert!(backward <= 1e-14, "{name}: backward error {backward:e}");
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

/// The Panda with its joints' viscous damping (spring-dampers) and gravity.
#[cfg(feature = "urdf")]
#[test]
fn panda_with_damping_and_gravity() {
    let mut b = kane::urdf::load_file(
        format!(
            "{}/tests/data/urdf/panda/panda.urdf",
            env!("CARGO_MANIFEST_DIR")
        ),
        &kane::urdf::UrdfOptions::default()
            .with_joint_dynamics(kane::urdf::JointDynamics::ViscousDamping)
            .with_mimic(kane::urdf::MimicJoints::Independent),
    )
    .unwrap()
    .into_builder()
    .unwrap();
    b.add_force(kane::UniformGravity {
        acceleration: nalgebra::Vector3::new(0.0, 0.0, -9.81),
    });
    let model = b.build().unwrap();
    assert!(model.force_elements().len() > 1);
    check(&model, "panda_damped");
}
