//! Linearization against analytic results: a compound pendulum, once as a
//! revolute joint (no constraints) and once as a free body closed to the
//! ground by a hinge (five holonomic rows, a quaternion among the
//! coordinates), about the hanging equilibrium and about an inverted one.

use kane::constraints::{ConstraintSet, HingeClosure};
use kane::linearize::Linearizer;
use kane::{Body, Joint, Model, ModelBuilder, Parent, UniformGravity};
use nalgebra::{UnitQuaternion, Vector3};

const MASS: f64 = 2.0;
const D: f64 = 0.4; // pivot to centre of mass, m
const G: f64 = 9.81;

/// A box whose centre of mass sits D along body x from the body origin
/// (the pivot); I_zz about the centre of mass from the box formula.
fn bob() -> (Body, f64) {
    let dims = Vector3::new(0.3, 0.1, 0.05);
    let body = Body::cuboid("bob", MASS, dims)
        .unwrap()
        .with_center_of_mass(Vector3::new(D, 0.0, 0.0))
        .unwrap();
    let izz = MASS * (dims.x * dims.x + dims.y * dims.y) / 12.0;
    (body, izz + MASS * D * D)
}

fn gravity(mb: &mut ModelBuilder) {
    mb.add_force(UniformGravity {
        acceleration: Vector3::new(0.0, -G, 0.0),
    });
}

fn closed_pendulum() -> (Model, ConstraintSet) {
    let mut mb = ModelBuilder::new();
    let (body, _) = bob();
    let b = mb
        .add_body(body, Parent::Ground, Joint::free("free"))
        .unwrap();
    gravity(&mut mb);
    let model = mb.build().unwrap();
    let hinge = HingeClosure::to_ground(
        "pivot",
        b,
        Vector3::zeros(),
        Vector3::z(),
        Vector3::zeros(),
        Vector3::z(),
    );
    let set = ConstraintSet::new(&model, vec![Box::new(hinge)]).unwrap();
    (model, set)
}

/// q of the free body hanging at angle `theta` from straight down.
fn free_q(theta: f64) -> Vec<f64> {
    let r =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -std::f64::consts::FRAC_PI_2 + theta);
    vec![0.0, 0.0, 0.0, r.w, r.i, r.j, r.k]
}

#[test]
fn hinge_closed_pendulum_has_the_analytic_eigenvalues_and_input_gain() {
    let (model, set) = closed_pendulum();
    let (_, i_o) = bob();
    let omega = (MASS * G * D / i_o).sqrt();
    let mut lin = Linearizer::new(&model, &set).unwrap().inputs(&[5]);
    let lm = lin.linearize(0.0, &free_q(0.0), &[0.0; 6]).unwrap();
    // One coordinate (the rotation about z) and one speed remain.
    assert_eq!(
        (lm.coordinates.as_slice(), lm.speeds.as_slice()),
        (&[5][..], &[5][..])
    );
    let ev = lm.eigenvalues();
    let err = ev
        .iter()
        .zip([-omega, omega])
        .map(|(e, w)| ((e.re).powi(2) + (e.im - w).powi(2)).sqrt() / omega)
        .fold(0.0f64, f64::max);
    println!("hinge-closed pendulum: eigenvalues {ev:?}, ω = {omega}, relative error {err:e}");
    assert!(err < 1e-10, "relative eigenvalue error {err:e}");
    // A = [[0, 1], [−ω², 0]], B = [0, 1/I_O].
    assert!((lm.a[(1, 0)] + omega * omega).abs() < 1e-10 * omega * omega);
    assert!((lm.a[(0, 1)] - 1.0).abs() < 1e-12);
    assert!((lm.b[(1, 0)] - 1.0 / i_o).abs() < 1e-13 / i_o, "B {}", lm.b);
    assert!(lm.b[(0, 0)].abs() < 1e-15);
}

#[test]
fn inverted_pendulum_has_real_eigenvalues() {
    let (model, set) = closed_pendulum();
    let (_, i_o) = bob();
    let omega = (MASS * G * D / i_o).sqrt();
    let mut lin = Linearizer::new(&model, &set).unwrap();
    let lm = lin
        .linearize(0.0, &free_q(std::f64::consts::PI), &[0.0; 6])
        .unwrap();
    let ev = lm.eigenvalues();
    for (e, w) in ev.iter().zip([-omega, omega]) {
        assert!(
            (e.re - w).abs() < 1e-10 * omega && e.im.abs() < 1e-10 * omega,
            "{ev:?}"
        );
    }
}

#[test]
fn revolute_pendulum_matches_the_hinge_closed_one() {
    // The same pendulum as a tree (no constraints): the two formulations'
    // linearizations must agree.
    let mut mb = ModelBuilder::new();
    let (body, i_o) = bob();
    mb.add_body(body, Parent::Ground, Joint::revolute("pivot", Vector3::z()))
        .unwrap();
    gravity(&mut mb);
    let model = mb.build().unwrap();
    let set = ConstraintSet::new(&model, vec![]).unwrap();
    let mut lin = Linearizer::new(&model, &set).unwrap().inputs(&[0]);
    let lm = lin
        .linearize(0.0, &[-std::f64::consts::FRAC_PI_2], &[0.0])
        .unwrap();
    let omega2 = MASS * G * D / i_o;
    assert!((lm.a[(1, 0)] + omega2).abs() < 1e-11 * omega2, "{}", lm.a);
    assert!((lm.b[(1, 0)] - 1.0 / i_o).abs() < 1e-13 / i_o);
}

#[test]
fn an_operating_point_off_the_constraints_is_refused() {
    let (model, set) = closed_pendulum();
    let mut q = free_q(0.0);
    q[0] = 1e-3; // the pivot moved 1 mm off its ground point
    let mut lin = Linearizer::new(&model, &set).unwrap();
    match lin.linearize(0.0, &q, &[0.0; 6]) {
        Err(kane::Error::Constraint(kane::constraints::ConstraintError::Violated {
            constraint,
            level,
            ..
        })) => {
            assert_eq!((constraint.as_str(), level), ("pivot", "position"));
        }
        other => panic!("expected a violated-constraint error, got {other:?}"),
    }
}

#[test]
fn an_unconstrained_linearizer_needs_only_the_model() {
    // A rod of length L on a hinge at its end, hanging under gravity:
    // θ̈ = −(3 g / 2 L) cos θ, so about θ0 = −π/2 (hanging down)
    // A = [[0, 1], [−3 g / (2 L), 0]] (issue 20, point 13: it needed an
    // empty ConstraintSet).
    let (g, len) = (9.81, 0.7);
    let mut mb = kane::ModelBuilder::new();
    mb.add_body(
        kane::Body::slender_rod("rod", 1.3, len, nalgebra::Vector3::x())
            .unwrap()
            .with_center_of_mass(nalgebra::Vector3::new(len / 2.0, 0.0, 0.0))
            .unwrap(),
        kane::Parent::Ground,
        kane::Joint::revolute("hinge", nalgebra::Vector3::z()),
    )
    .unwrap();
    mb.add_force(kane::UniformGravity {
        acceleration: nalgebra::Vector3::new(0.0, -g, 0.0),
    });
    let model = mb.build().unwrap();
    let q0 = [-std::f64::consts::FRAC_PI_2];
    let lin = kane::linearize::Linearizer::unconstrained(&model)
        .unwrap()
        .step(1e-4)
        .linearize(0.0, &q0, &[0.0])
        .unwrap();
    let expected = -3.0 * g / (2.0 * len);
    // Central differences of cos θ with step 1e-4: relative error h²/6.
    assert!(
        (lin.a[(1, 0)] - expected).abs() < 1e-7 * expected.abs(),
        "{}",
        lin.a
    );
    assert!((lin.a[(0, 1)] - 1.0).abs() < 1e-12 && lin.a[(0, 0)].abs() < 1e-12);
    // The same as with an empty set of one's own.
    let empty = kane::constraints::ConstraintSet::new(&model, Vec::new()).unwrap();
    let with_set = kane::linearize::Linearizer::new(&model, &empty)
        .unwrap()
        .step(1e-4)
        .linearize(0.0, &q0, &[0.0])
        .unwrap();
    assert_eq!(lin, with_set);
}
