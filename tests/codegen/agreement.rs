//! The recorded equations (read as a program) against the generic core at
//! 1,000 random states per model.

use crate::common::Rng;
use kane::codegen;
use kane::{ForwardDynamics, Model, Workspace};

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

/// Over `n` random states (those of [`worst_interpreted`] for the same
/// seed): the largest difference (`rel_err`) between the generic core's own
/// two formulations of du/dt, the mass-matrix path and the articulated-body
/// recursion. Both are exact in exact arithmetic, so this is how far
/// round-off alone moves du/dt at these states (it grows with the condition
/// of M: 1e-15 on the space robot, 1e-12 on the floating tree).
pub fn generic_spread(model: &Model, n: usize, seed: u64) -> f64 {
    let mm = model
        .clone()
        .with_forward_dynamics(ForwardDynamics::MassMatrix);
    let ab = model
        .clone()
        .with_forward_dynamics(ForwardDynamics::ArticulatedBody);
    let (mut wm, mut wa) = (Workspace::new(&mm), Workspace::new(&ab));
    let mut rng = Rng(seed);
    let nu = model.nu();
    let (mut a, mut b) = (vec![0.0; nu], vec![0.0; nu]);
    let mut spread = 0.0f64;
    for _ in 0..n {
        let (t, q, u) = random_state(model, &mut rng);
        mm.udot(&mut wm, t, &q, &u, &mut a).unwrap();
        ab.udot(&mut wa, t, &q, &u, &mut b).unwrap();
        spread = spread.max(rel_err(&a, &b));
    }
    spread
}

/// The recorded equations solve the core's equations to round-off
/// (backward error), and their du/dt is as close to the core's as the
/// core's two formulations are to each other, worst state against worst
/// state: the largest difference within 4 times the largest spread (the
/// generated code is a third formulation, with its own rounding) or 1e-14,
/// whichever is larger (state by state the ratio varies more: up to about
/// 90 where the spread happens to be tiny). Measured at these states: 0.5 (bicycle) to
/// 2.1 (floating tree) times the spread where 4 times it is above 1e-14
/// (the space robot's 4.3e-15 is under the 1e-14 floor, 6.5 times its
/// spread of 6.7e-16). A wrong term differs by its own
/// size. Which of the two is nearer the exact du/dt is measured against a
/// double-double evaluation in `src/codegen/exact.rs`: the generated code
/// is, on five of these six models (on the 12-link chain it lies between
/// the core's two paths).
fn check(model: &Model, name: &str) {
    let (forward, backward) = worst_interpreted(model, name, 1000, 7);
    let spread = generic_spread(model, 1000, 7);
    println!(
        "{name}: du/dt {forward:.2e} from the core's (the core's own spread {spread:.2e}), backward error {backward:.2e}"
    );
    assert!(backward <= 1e-14, "{name}: backward error {backward:e}");
    let bound = (4.0 * spread).max(1e-14);
    assert!(
        forward <= bound,
        "{name}: du/dt {forward:e} from the core's, bound {bound:e}"
    );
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
