//! The free root's rows of Kane's equations, formed in closed form on the
//! mass-matrix path (`src/algorithms/free_root.rs`), against two formulations
//! that do not use them: the mass matrix column by column from the recursive
//! Newton-Euler inverse dynamics (`M e_r = τ(q, 0, e_r) − τ(q, 0, 0)`), and
//! du/dt from the articulated-body recursion. The free joint is placed in
//! the ground by a rotation and a translation and the base body hangs from
//! the joint's child side by another (so the rotation speeds turn about a
//! point away from the body origin, `h_p` and `J_p` of the closed form), and
//! with identity placements.

mod common;

use common::{EverySpeed, Rng};
use kane::{
    Body, BodyId, ForwardDynamics, Joint, Model, ModelBuilder, Parent, UniformGravity, Workspace,
};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

/// A body of mass `m` with its mass centre off the origin and a full inertia
/// tensor (off-diagonal products).
fn body(name: &str, m: f64, c: Vector3<f64>) -> Body {
    let i = Matrix3::new(0.30, 0.02, -0.01, 0.02, 0.25, 0.03, -0.01, 0.03, 0.20) * m;
    Body::new(name, m, c, i).unwrap()
}

fn placement(t: [f64; 3], axis: [f64; 3], angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_scaled_axis(Vector3::from(axis).normalize() * angle),
    )
}

/// A free base carrying a two-link arm and a single-link branch; `placed`
/// puts the free joint's frames off the identity.
fn model(placed: bool) -> Model {
    let mut b = ModelBuilder::new();
    let mut root = Joint::free("base");
    if placed {
        root = root
            .with_parent_placement(placement([0.4, -1.2, 2.5], [0.3, -0.5, 0.8], 0.7))
            .with_child_placement(placement([0.15, -0.35, 0.25], [-0.6, 0.2, 0.4], -1.1));
    }
    let base = b
        .add_body(
            body("base", 5.0, Vector3::new(0.05, -0.03, 0.08)),
            Parent::Ground,
            root,
        )
        .unwrap();
    let upper: BodyId = b
        .add_body(
            body("upper", 1.2, Vector3::new(0.2, 0.01, 0.0)),
            base,
            Joint::revolute("shoulder", Vector3::new(0.0, 0.6, 0.8))
                .with_parent_placement(placement([0.3, 0.1, -0.2], [1.0, 0.0, 0.0], 0.4)),
        )
        .unwrap();
    b.add_body(
        body("lower", 0.8, Vector3::new(0.15, 0.0, 0.02)),
        upper,
        Joint::revolute("elbow", Vector3::z()).with_parent_placement(placement(
            [0.4, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            -0.3,
        )),
    )
    .unwrap();
    b.add_body(
        body("antenna", 0.5, Vector3::new(0.0, 0.0, 0.1)),
        base,
        Joint::prismatic("mast", Vector3::new(0.2, 0.3, 0.9).normalize())
            .with_parent_placement(placement([-0.2, 0.25, 0.1], [0.0, 0.0, 1.0], 0.9)),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.5, -1.0, -9.81),
    });
    b.add_force(EverySpeed);
    b.build().unwrap()
}

fn state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = (0..model.nq()).map(|_| rng.range(-1.0, 1.0)).collect();
    // The free joint's quaternion is q[3..7]; any non-zero one (normalized on use).
    q[3] += 2.0;
    let u = (0..model.nu()).map(|_| rng.range(-2.0, 2.0)).collect();
    (q, u)
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |a, b| a.max(b.abs()))
}

#[test]
fn the_mass_matrix_equals_the_one_from_inverse_dynamics() {
    for placed in [false, true] {
        let m = model(placed).with_forward_dynamics(ForwardDynamics::MassMatrix);
        let nu = m.nu();
        let mut rng = Rng(7 + placed as u64);
        let mut ws = Workspace::new(&m);
        for _ in 0..20 {
            let (q, _) = state(&m, &mut rng);
            let mass = m.mass_matrix(&mut ws, 0.0, &q).unwrap().clone();
            let zeros = vec![0.0; nu];
            let tau0 = m
                .inverse_dynamics(&mut ws, 0.0, &q, &zeros, &zeros)
                .unwrap()
                .generalized_forces()
                .to_vec();
            let scale = max_abs(mass.iter().copied());
            for r in 0..nu {
                let mut e = zeros.clone();
                e[r] = 1.0;
                let tau = m.inverse_dynamics(&mut ws, 0.0, &q, &zeros, &e).unwrap();
                for s in 0..nu {
                    let column = tau.generalized_forces()[s] - tau0[s];
                    let err = (mass[(s, r)] - column).abs() / scale;
                    assert!(
                        err < 1e-14,
                        "placed {placed}: M[{s}][{r}] {} vs {column} ({err:e})",
                        mass[(s, r)]
                    );
                }
            }
        }
    }
}

#[test]
fn du_dt_equals_the_articulated_body_recursion() {
    for placed in [false, true] {
        let mm = model(placed).with_forward_dynamics(ForwardDynamics::MassMatrix);
        let aba = mm
            .clone()
            .with_forward_dynamics(ForwardDynamics::ArticulatedBody);
        let (mut ws_mm, mut ws_aba) = (Workspace::new(&mm), Workspace::new(&aba));
        let nu = mm.nu();
        let mut rng = Rng(11 + placed as u64);
        for _ in 0..50 {
            let (q, u) = state(&mm, &mut rng);
            let t = rng.range(0.0, 1.0);
            let (mut a, mut b) = (vec![0.0; nu], vec![0.0; nu]);
            mm.udot(&mut ws_mm, t, &q, &u, &mut a).unwrap();
            aba.udot(&mut ws_aba, t, &q, &u, &mut b).unwrap();
            let scale = max_abs(b.iter().copied());
            let err = max_abs(a.iter().zip(&b).map(|(x, y)| x - y)) / scale;
            assert!(err < 1e-13, "placed {placed}: {a:?} vs {b:?} ({err:e})");
        }
    }
}
