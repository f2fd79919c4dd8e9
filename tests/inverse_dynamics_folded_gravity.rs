//! Uniform gravity folded into the ground's acceleration (the recursion
//! starts from `a_ground = (0, −g)` instead of adding `m_k g` at every mass
//! centre, see `src/algorithms/rnea.rs`): checked against the same field
//! given as a user's force element, which the recursion cannot fold and so
//! evaluates per body, on the shared URDF robots (fixed and floating base,
//! damping elements, a prescribed joint), on two trees on the ground, with several
//! fields summed and beside central gravity; and a non-finite field refused.
#![cfg(feature = "urdf")]

mod common;
#[path = "common/urdf_cases.rs"]
mod urdf_cases;

use common::Rng;
use kane::gravity::CentralGravity;
use kane::kinematics::Kinematics;
use kane::{
    Body, EvalError, ForceAccumulator, ForceElement, Joint, Model, ModelBuilder, Parent,
    UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Vector3};
use urdf_cases::{inf_norm, random_state, urdf_cases};

/// Round-off bound relative to the size of τ: the two evaluations differ by
/// the order of a few operations per body (measured at most 1.7e-15); a field
/// folded with the wrong sign, twice or not at all gives 1e-2 and more.
const ROUNDOFF: f64 = 1e-13;
const G: Vector3<f64> = Vector3::new(0.3, -0.2, -9.81);

/// `m_k g` at every mass centre: `UniformGravity`'s forces, from an element
/// of another type, so that the inverse dynamics evaluates it per body.
#[derive(Debug)]
struct PerBodyField(Vector3<f64>);

impl ForceElement for PerBodyField {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let model = kin.model();
        for id in model.body_ids() {
            let m = model.body(id)?.mass();
            forces.add_force_at_center_of_mass(id, &(self.0 * m))?;
        }
        Ok(())
    }

    fn is_gravity(&self) -> bool {
        true
    }
}

fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    d / (1.0 + inf_norm(b))
}

/// Two trees on the ground: a free box carrying a pendulum, and a
/// two-link arm on its own base (both roots' recursions start from the
/// ground's acceleration).
fn two_trees() -> ModelBuilder {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("box", 3.0, Vector3::new(0.4, 0.3, 0.2)).unwrap(),
            Parent::Ground,
            Joint::free("box"),
        )
        .unwrap();
    let rod = |name: &str| {
        Body::solid_cylinder(name, 0.7, 0.02, 0.5, Vector3::x())
            .unwrap()
            .with_center_of_mass(Vector3::new(0.25, 0.01, -0.02))
            .unwrap()
    };
    b.add_body(
        rod("pendulum"),
        base,
        Joint::revolute("hinge", Vector3::new(0.0, 0.6, 0.8))
            .with_parent_placement(Isometry3::translation(0.2, 0.0, 0.1)),
    )
    .unwrap();
    let upper = b
        .add_body(
            rod("upper"),
            Parent::Ground,
            Joint::revolute("shoulder", Vector3::z())
                .with_parent_placement(Isometry3::translation(2.0, 1.0, 0.0)),
        )
        .unwrap();
    b.add_body(
        rod("fore"),
        upper,
        Joint::revolute("elbow", Vector3::y())
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
    )
    .unwrap();
    b
}

type Factory = Box<dyn Fn() -> ModelBuilder>;

/// The shared URDF cases (four robots, fixed and floating, the test tree
/// also with its elbow prescribed; damping elements that stay per body)
/// and the two trees.
fn cases() -> Vec<(String, Factory)> {
    let mut out: Vec<(String, Factory)> = urdf_cases()
        .into_iter()
        .map(|(label, f)| (label, Box::new(move || f().0) as Factory))
        .collect();
    out.push(("two trees".to_owned(), Box::new(two_trees)));
    out
}

/// τ and the drive forces of the inverse dynamics and of the generalized
/// gravity at a random state.
fn evaluate(model: &Model, seed: u64) -> [Vec<f64>; 4] {
    let (q, u, a) = random_state(model, &mut Rng(seed));
    let mut ws = Workspace::new(model);
    let id = model.inverse_dynamics(&mut ws, 0.3, &q, &u, &a).unwrap();
    let (tau, drive) = (id.generalized_forces().to_vec(), id.drive_forces().to_vec());
    let g = model.generalized_gravity(&mut ws, 0.3, &q).unwrap();
    [
        tau,
        drive,
        g.generalized_forces().to_vec(),
        g.drive_forces().to_vec(),
    ]
}

fn assert_same(label: &str, folded: &Model, per_body: &Model) {
    for seed in 1..4 {
        let (x, y) = (evaluate(folded, seed), evaluate(per_body, seed));
        for (what, (a, b)) in ["τ", "drive forces", "gravity τ", "gravity drives"]
            .iter()
            .zip(x.iter().zip(&y))
        {
            let err = rel_diff(a, b);
            assert!(err <= ROUNDOFF, "{label} seed {seed} {what}: {err:e}");
        }
        // The field is felt: the cases are not trivially equal.
        assert!(inf_norm(&x[2]) > 1e-3, "{label}: no gravity torque");
    }
}

#[test]
fn folded_uniform_gravity_equals_the_per_body_field() {
    for (label, builder) in cases() {
        let mut folded = builder();
        folded.add_force(UniformGravity { acceleration: G });
        let mut per_body = builder();
        per_body.add_force(PerBodyField(G));
        assert_same(&label, &folded.build().unwrap(), &per_body.build().unwrap());
    }
}

#[test]
fn several_uniform_fields_are_summed_and_other_gravity_stays_per_body() {
    let (g1, g2) = (Vector3::new(0.0, 0.0, -9.81), Vector3::new(1.5, -0.5, 0.25));
    let central = || {
        CentralGravity::new(3.986e14)
            .unwrap()
            .with_center(Vector3::new(0.0, 0.0, -6.4e6))
            .unwrap()
    };
    for (label, builder) in cases() {
        let mut folded = builder();
        folded.add_force(UniformGravity { acceleration: g1 });
        folded.add_force(central());
        folded.add_force(UniformGravity { acceleration: g2 });
        let mut per_body = builder();
        per_body.add_force(PerBodyField(g1 + g2));
        per_body.add_force(central());
        assert_same(&label, &folded.build().unwrap(), &per_body.build().unwrap());
    }
}

#[test]
fn a_non_finite_uniform_field_is_refused() {
    for bad in [f64::NAN, f64::INFINITY] {
        let mut b = two_trees();
        b.add_force(UniformGravity {
            acceleration: Vector3::new(0.0, bad, -9.81),
        });
        let model = b.build().unwrap();
        let (q, zeros) = (model.neutral_q(), vec![0.0; model.nu()]);
        let mut ws = Workspace::new(&model);
        let err = model
            .inverse_dynamics(&mut ws, 0.0, &q, &zeros, &zeros)
            .unwrap_err();
        assert!(
            matches!(&err, EvalError::NonFiniteInput { source_name, .. } if source_name.contains("uniform gravity")),
            "{err}"
        );
        let err = model.generalized_gravity(&mut ws, 0.0, &q).unwrap_err();
        assert!(matches!(err, EvalError::NonFiniteInput { .. }), "{err}");
    }
    // Two finite fields whose sum overflows.
    let mut b = two_trees();
    for _ in 0..2 {
        b.add_force(UniformGravity {
            acceleration: Vector3::new(f64::MAX, 0.0, 0.0),
        });
    }
    let model = b.build().unwrap();
    let (q, zeros) = (model.neutral_q(), vec![0.0; model.nu()]);
    let mut ws = Workspace::new(&model);
    assert!(
        model
            .inverse_dynamics(&mut ws, 0.0, &q, &zeros, &zeros)
            .is_err()
    );
}
