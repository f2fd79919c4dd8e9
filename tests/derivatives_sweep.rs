//! The all-columns sweep of the exact derivatives against the reference
//! formulation, one tangent pass per column
//! (`DynamicsDerivatives::use_tangent_reference`): `∂τ/∂δq`, `∂τ/∂u`, `M`
//! and the derivatives of du/dt, to round-off, on random trees with every
//! joint kind (free, spherical, planar, revolute, prismatic, fixed, and
//! prescribed revolute and prescribed prismatic joints), free or fixed
//! roots, a second tree on the ground, random placements, masses and
//! states, uniform gravity, joint spring-dampers and a constant couple on
//! a body; and on the hand-built
//! tree of the other derivative tests. Both formulations compute the same
//! quantity from the same base pass, so they agree to round-off: the bound
//! is 2e-12 relative to `max(1, |J|∞)` (measured worst on 2000 cases:
//! 4.3e-13, `PROPTEST_CASES=2000 KANE_PROPERTIES_MEASURE=1 cargo test
//! --release --test derivatives_sweep -- --nocapture | grep MEASURE | sort
//! -k3 -g`); a wrong term gives 1e-3 and more.

mod derivatives_tree;

use kane::kinematics::Kinematics;
use kane::motion::Sinusoid;
use kane::{
    Body, BodyId, DynamicsDerivatives, EvalError, ForceAccumulator, ForceDerivatives, ForceElement,
    Joint, Model, ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace,
};
use nalgebra::{DMatrix, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

const ROUNDOFF: f64 = 2e-12;

fn config() -> ProptestConfig {
    let default = if cfg!(debug_assertions) { 16 } else { 256 };
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// One link: joint kind (0..8), parent (an index below it, taken modulo),
/// placement numbers, body numbers, an axis, and a spring's constants.
#[derive(Debug, Clone)]
struct Link {
    kind: u8,
    parent: usize,
    place: [f64; 12],
    body: [f64; 10],
    axis: [f64; 3],
    spring: Option<(f64, f64, f64)>,
}

fn link() -> impl Strategy<Value = Link> {
    (
        0u8..8,
        0usize..64,
        prop::array::uniform12(-0.8..0.8f64),
        prop::array::uniform10(0.0..1.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        prop::option::of((0.0..50.0f64, 0.0..3.0f64, -0.5..0.5f64)),
    )
        .prop_map(|(kind, parent, place, body, axis, spring)| Link {
            kind,
            parent,
            place,
            body,
            axis,
            spring,
        })
}

fn iso(p: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(p[3], p[4], p[5]) * 2.0),
    )
}

fn body(name: &str, x: &[f64; 10]) -> Body {
    let m = 0.1 + 2.0 * x[0];
    // A physical central inertia, `tr(Σ) 1 − Σ` of a second moment
    // `Σ = A Aᵀ + a diagonal` (so the triangle inequality holds).
    let a = Matrix3::new(x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]) * 0.3;
    let sigma = a * a.transpose() + Matrix3::identity() * 0.01;
    let inertia = Matrix3::identity() * sigma.trace() - sigma;
    Body::new(
        name,
        m,
        Vector3::new(x[2], x[5], x[8]) * 0.4 - Vector3::repeat(0.2),
        inertia,
    )
    .unwrap()
}

fn joint(name: &str, l: &Link) -> Joint {
    let axis = Vector3::from(l.axis) + Vector3::new(0.0, 0.0, 1.5);
    let j = match l.kind {
        0 => Joint::free(name),
        1 => Joint::spherical(name),
        2 => Joint::planar(name, axis),
        3 => Joint::revolute(name, axis),
        4 => Joint::prismatic(name, axis),
        5 => Joint::fixed(name),
        6 => Joint::revolute(name, axis).prescribed(Sinusoid::new(0.4 + l.place[0], 1.7)),
        _ => Joint::prismatic(name, axis).prescribed(Sinusoid::new(0.2, 2.3 + l.place[1])),
    };
    j.with_parent_placement(iso(&l.place[..6]))
        .with_child_placement(iso(&l.place[6..]))
}

/// The tree: a root (free or a link of any kind on the ground), the links,
/// and, if `second`, one more root on the ground with the last link's kind.
fn build(root: &Link, links: &[Link], second: bool, g: [f64; 3]) -> Model {
    let mut b = ModelBuilder::new();
    let mut ids: Vec<BodyId> = Vec::new();
    let r = b
        .add_body(
            body("root", &root.body),
            Parent::Ground,
            joint("j_root", root),
        )
        .unwrap();
    ids.push(r);
    let mut springs = Vec::new();
    for (i, l) in links.iter().enumerate() {
        let parent = ids[l.parent % ids.len()];
        let id = b
            .add_body(
                body(&format!("b{i}"), &l.body),
                parent,
                joint(&format!("j{i}"), l),
            )
            .unwrap();
        if let (3 | 4, Some(s)) = (l.kind, l.spring) {
            springs.push((id, s));
        }
        ids.push(id);
    }
    if second {
        let l = links.last().unwrap_or(root);
        b.add_body(body("other", &l.body), Parent::Ground, joint("j_other", l))
            .unwrap();
    }
    b.add_force(UniformGravity {
        acceleration: Vector3::from(g),
    });
    b.add_force(WorldCouple {
        body: *ids.last().unwrap(),
        torque: Vector3::new(g[1], -g[2], g[0]) * 0.7,
    });
    for (joint, (stiffness, damping, rest)) in springs {
        b.add_force(SpringDamper {
            joint,
            stiffness,
            damping,
            rest,
        });
    }
    b.build().unwrap()
}

/// A constant couple in world components on one body: a body wrench the
/// uniform field does not account for, whose derivatives are zero (a pure
/// couple does not change as the body moves), so only the turning of the
/// axes it is projected on enters (`D_c` of the sweep).
#[derive(Debug)]
struct WorldCouple {
    body: BodyId,
    torque: Vector3<f64>,
}

impl ForceElement for WorldCouple {
    fn accumulate(
        &self,
        _kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        forces.add_torque(self.body, &self.torque)
    }

    fn add_derivatives(
        &self,
        _kin: &Kinematics<'_>,
        _d: &mut ForceDerivatives<'_>,
    ) -> Result<(), EvalError> {
        Ok(())
    }
}

fn relative(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    (got - want).amax() / want.amax().max(1.0)
}

/// The sweep's and the reference's results at one state, as the largest
/// relative difference per quantity.
fn compare(model: &Model, t: f64, q: &[f64], u: &[f64], udot: &[f64]) -> [f64; 7] {
    let mut ws = Workspace::new(model);
    let mut fast = DynamicsDerivatives::new(model);
    let mut reference = DynamicsDerivatives::new(model);
    reference.use_tangent_reference(true);
    model
        .inverse_dynamics_derivatives(&mut ws, &mut fast, t, q, u, udot)
        .unwrap();
    model
        .inverse_dynamics_derivatives(&mut ws, &mut reference, t, q, u, udot)
        .unwrap();
    let id = [
        relative(fast.tau_wrt_q(), reference.tau_wrt_q()),
        relative(fast.tau_wrt_u(), reference.tau_wrt_u()),
        relative(fast.tau_wrt_udot(), reference.tau_wrt_udot()),
    ];
    assert_eq!(fast.tau(), reference.tau());
    assert_eq!(
        fast.tau_wrt_udot(),
        &fast.tau_wrt_udot().transpose(),
        "the sweep's M is exactly symmetric"
    );
    model.udot_derivatives(&mut ws, &mut fast, t, q, u).unwrap();
    model
        .udot_derivatives(&mut ws, &mut reference, t, q, u)
        .unwrap();
    [
        id[0],
        id[1],
        id[2],
        relative(fast.tau_wrt_q(), reference.tau_wrt_q()),
        relative(fast.udot_wrt_q(), reference.udot_wrt_q()),
        relative(fast.udot_wrt_u(), reference.udot_wrt_u()),
        relative(fast.udot_wrt_tau(), reference.udot_wrt_tau()),
    ]
}

fn measure(e: &[f64]) {
    if std::env::var_os("KANE_PROPERTIES_MEASURE").is_some() {
        let worst = e.iter().copied().fold(0.0, f64::max);
        println!("MEASURE derivatives/sweep {worst:e}");
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn sweep_equals_the_tangent_pass_on_random_trees(
        root in link(),
        links in prop::collection::vec(link(), 0..9),
        second in any::<bool>(),
        g in prop::array::uniform3(-10.0..10.0f64),
        xi in prop::collection::vec(-1.5..1.5f64, 96),
        u in prop::collection::vec(-2.0..2.0f64, 96),
        udot in prop::collection::vec(-3.0..3.0f64, 96),
        t in 0.0..2.0f64,
    ) {
        let model = build(&root, &links, second, g);
        let nu = model.nu();
        let mut q = model.neutral_q();
        model.retract(&mut q, &xi[..nu]).unwrap();
        let e = compare(&model, t, &q, &u[..nu], &udot[..nu]);
        measure(&e);
        prop_assert!(e.iter().all(|&x| x <= ROUNDOFF), "{e:?}");
    }
}

#[test]
fn sweep_equals_the_tangent_pass_on_the_hand_built_tree() {
    for free_root in [true, false] {
        let model = derivatives_tree::tree(free_root);
        let (q, u, udot) = derivatives_tree::state(&model);
        let e = compare(&model, derivatives_tree::T, &q, &u, &udot);
        assert!(
            e.iter().all(|&x| x <= ROUNDOFF),
            "free root {free_root}: {e:?}"
        );
    }
}

/// A free root moving fast (the computation frame translates with it) and
/// a fixed-base chain: both roots' special cases.
#[test]
fn sweep_equals_the_tangent_pass_on_the_floating_chain() {
    let model = kane::models::floating_tree::floating_tree(3, 5).unwrap();
    let (q, u) = kane::models::floating_tree::sample_state(&model);
    let udot: Vec<f64> = (0..model.nu()).map(|i| (0.3 * i as f64).cos()).collect();
    let e = compare(&model, 0.0, &q, &u, &udot);
    assert!(e.iter().all(|&x| x <= ROUNDOFF), "{e:?}");
}
