//! Paths of the generator that the committed models and the random trees
//! (always a free root, identity root placements, revolute, prismatic,
//! spherical and fixed links, sinusoids without offset) do not take: a free
//! joint below the root, a planar joint, a free root with a rotated parent
//! placement under gravity, a second tree on the ground beside a free root,
//! trees of every root kind on the ground placed off the origin (each its
//! own reference point, so the placement's translation never enters),
//! spring-dampers with stiffness and a rest position, a spring on a
//! prescribed joint, a sinusoid with an offset. Each model's recorded
//! equations must solve the generic core's Kane's equations to round-off
//! (backward error, as in `agreement`) and give its dq/dt exactly; each
//! was shown to catch a hand-applied mutant of the path it covers.

use kane::motion::{OneMinusCos, Polynomial, Sinusoid, Sum};
use kane::{Body, Joint, Model, ModelBuilder, Parent, SpringDamper, UniformGravity, Workspace};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::sync::Arc;

use crate::agreement::{backward_error, random_state, worst_interpreted};
use crate::common::Rng;
use kane::codegen;

fn placement(t: [f64; 3], rotation: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_scaled_axis(Vector3::from(rotation)),
    )
}

fn block(name: &str, mass: f64, com: [f64; 3]) -> Body {
    Body::cuboid(name, mass, Vector3::new(0.6, 0.4, 0.3))
        .unwrap()
        .with_center_of_mass(Vector3::from(com))
        .unwrap()
}

fn gravity() -> UniformGravity {
    UniformGravity {
        acceleration: Vector3::new(0.3, -1.2, -9.81),
    }
}

/// The recorded du/dt solves the core's equations to a backward error of
/// 1e-14 at 1,000 random states, and the recorded dq/dt is the core's.
fn check(model: &Model, name: &str) {
    let (forward, backward) = worst_interpreted(model, name, 1000, 5);
    println!("{name}: du/dt {forward:.2e} from the core's, backward error {backward:.2e}");
    assert!(backward <= 1e-14, "{name}: backward error {backward:e}");
    let code = codegen::generate(model, name).unwrap();
    let mut rng = Rng(9);
    let (mut qa, mut qb) = (vec![0.0; model.nq()], vec![0.0; model.nq()]);
    for _ in 0..200 {
        let (_, q, u) = random_state(model, &mut rng);
        code.interpret_qdot(&q, &u, &mut qa).unwrap();
        model.qdot(&q, &u, &mut qb).unwrap();
        assert!(qa == qb, "{name}: dq/dt {qa:?} != {qb:?}");
    }
}

/// A free root placed with a rotation and a translation, carrying a body on
/// a free joint (rotated placements on both sides), a body on a planar joint
/// with a skew normal, and a body on a spherical joint, under gravity.
#[test]
fn free_and_planar_joints_below_a_rotated_free_root() {
    let mut b = ModelBuilder::new();
    let root = b
        .add_body(
            block("root", 3.0, [0.05, -0.02, 0.01]),
            Parent::Ground,
            Joint::free("root")
                .with_parent_placement(placement([0.4, -0.2, 1.0], [0.3, -0.5, 0.9])),
        )
        .unwrap();
    let floater = b
        .add_body(
            block("floater", 1.5, [0.1, 0.03, -0.04]),
            Parent::Body(root),
            Joint::free("floater")
                .with_parent_placement(placement([0.3, 0.1, -0.2], [0.2, 0.7, -0.1]))
                .with_child_placement(placement([-0.1, 0.05, 0.02], [-0.4, 0.1, 0.3])),
        )
        .unwrap();
    b.add_body(
        block("slider", 0.8, [0.0, 0.08, 0.02]),
        Parent::Body(floater),
        Joint::planar("plane", Vector3::new(1.0, 2.0, 2.0).normalize())
            .with_parent_placement(placement([0.2, 0.0, 0.1], [0.0, 0.3, 0.0])),
    )
    .unwrap();
    b.add_body(
        block("ball", 0.7, [0.05, 0.0, 0.1]),
        Parent::Body(root),
        Joint::spherical("socket")
            .with_parent_placement(placement([-0.3, 0.2, 0.0], [0.1, 0.0, 0.2])),
    )
    .unwrap();
    b.add_force(gravity());
    check(&b.build().unwrap(), "free_and_planar");
}

/// A free root and, beside it, a revolute-prismatic-revolute chain on the
/// ground with springs (stiffness, damping, rest) on its joints, under
/// gravity: the ground tree is in the field, the root's subtree falls with it.
#[test]
fn a_sprung_tree_on_the_ground_beside_a_free_root() {
    let mut b = ModelBuilder::new();
    let root = b
        .add_body(
            block("root", 2.0, [0.02, 0.0, -0.03]),
            Parent::Ground,
            Joint::free("root"),
        )
        .unwrap();
    b.add_body(
        block("arm", 0.9, [0.2, 0.0, 0.0]),
        Parent::Body(root),
        Joint::revolute("root_hinge", Vector3::y()),
    )
    .unwrap();
    let post = b
        .add_body(
            block("post", 1.2, [0.0, 0.1, 0.3]),
            Parent::Ground,
            Joint::revolute("post_hinge", Vector3::new(0.0, 0.6, 0.8))
                .with_parent_placement(placement([1.0, 2.0, 0.0], [0.0, 0.0, 0.4])),
        )
        .unwrap();
    let carriage = b
        .add_body(
            block("carriage", 0.6, [0.05, 0.0, 0.0]),
            Parent::Body(post),
            Joint::prismatic("rail", Vector3::new(0.0, 0.0, 1.0))
                .with_parent_placement(placement([0.1, 0.2, 0.3], [0.5, 0.0, 0.0])),
        )
        .unwrap();
    let tip = b
        .add_body(
            block("tip", 0.4, [0.15, 0.0, 0.05]),
            Parent::Body(carriage),
            Joint::revolute("tip_hinge", Vector3::x()),
        )
        .unwrap();
    for (joint, stiffness, damping, rest) in [
        (post, 12.0, 0.3, 0.25),
        (carriage, 40.0, 1.5, -0.1),
        (tip, 3.0, 0.05, 0.6),
    ] {
        b.add_force(SpringDamper {
            joint,
            stiffness,
            damping,
            rest,
        });
    }
    b.add_force(gravity());
    check(&b.build().unwrap(), "ground_tree");
}

/// Prescribed joints: a sinusoid with an offset and a phase, a sum of a
/// polynomial and a one-minus-cosine on a prismatic joint, and a
/// spring-damper on a prescribed joint (which the drive takes up: no du/dt
/// changes) between free joints whose speeds it must not touch.
#[test]
fn prescribed_offsets_and_a_spring_on_a_prescribed_joint() {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            block("base", 4.0, [0.0, 0.0, 0.0]),
            Parent::Ground,
            Joint::revolute("base_hinge", Vector3::z()),
        )
        .unwrap();
    let driven = b
        .add_body(
            block("driven", 1.0, [0.2, 0.05, 0.0]),
            Parent::Body(base),
            Joint::revolute("driven_hinge", Vector3::x())
                .with_parent_placement(placement([0.5, 0.0, 0.0], [0.0, 0.0, 0.0]))
                .prescribed(Sinusoid {
                    amplitude: 0.3,
                    angular_frequency: 1.7,
                    phase: 0.4,
                    offset: 0.9,
                }),
        )
        .unwrap();
    let slide = b
        .add_body(
            block("slide", 0.5, [0.0, 0.1, 0.0]),
            Parent::Body(driven),
            Joint::prismatic("slide_rail", Vector3::new(0.6, 0.0, 0.8)).prescribed(Sum(vec![
                Arc::new(Polynomial {
                    coefficients: vec![0.1, -0.2, 0.05, 0.01],
                }),
                Arc::new(OneMinusCos {
                    amplitude: 0.2,
                    angular_frequency: 2.3,
                }),
            ])),
        )
        .unwrap();
    let last = b
        .add_body(
            block("last", 0.3, [0.1, 0.0, 0.0]),
            Parent::Body(slide),
            Joint::revolute("last_hinge", Vector3::y()),
        )
        .unwrap();
    for (joint, stiffness) in [(driven, 25.0), (slide, 30.0), (last, 2.0)] {
        b.add_force(SpringDamper {
            joint,
            stiffness,
            damping: 0.7,
            rest: 0.2,
        });
    }
    b.add_force(gravity());
    check(&b.build().unwrap(), "prescribed_offsets");
}

/// The interpreter's pivot test fails a NaN pivot (a NaN joint angle: the
/// mass matrix does not depend on the root's attitude), as the generated
/// code's `!(d > bound)` does.
#[test]
fn a_nan_pivot_fails_the_interpreted_pivot_test() {
    let model = kane::models::chain::chain(2).unwrap();
    let code = codegen::generate(&model, "chain2").unwrap();
    let mut q = model.neutral_q();
    q[8] = f64::NAN;
    let mut out = vec![0.0; model.nu()];
    let err = code
        .interpret(0.0, &q, &vec![0.0; model.nu()], &mut out)
        .unwrap_err();
    assert!(
        matches!(err, kane::EvalError::MassMatrixNotPositiveDefinite { ref pivot, .. } if pivot.is_nan()),
        "{err}"
    );
}

/// A tree on the ground beside a free root: du/dt does not depend on where
/// the root is (uniform gravity, and the trees share no body), so the
/// recorded equations with the root moved 1 km and 1,000 km away must solve
/// the core's equations at the root's original position to round-off. (The
/// trees used to be placed relative to the root: a backward error of 4e-10
/// at 1 km, a wrong mass matrix by 1,000 km.)
#[test]
fn a_tree_on_the_ground_does_not_see_how_far_the_free_root_is() {
    let mut b = ModelBuilder::new();
    b.add_body(
        block("root", 2.0, [0.0; 3]),
        Parent::Ground,
        Joint::free("root"),
    )
    .unwrap();
    let post = b
        .add_body(
            block("post", 1.2, [0.0, 0.1, 0.3]),
            Parent::Ground,
            Joint::revolute("post_hinge", Vector3::new(0.0, 0.6, 0.8)),
        )
        .unwrap();
    b.add_body(
        block("tip", 0.6, [0.05, 0.0, 0.0]),
        Parent::Body(post),
        Joint::revolute("tip_hinge", Vector3::x())
            .with_parent_placement(placement([0.1, 0.2, 0.3], [0.5, 0.0, 0.0])),
    )
    .unwrap();
    b.add_force(gravity());
    let model = b.build().unwrap();
    let code = codegen::generate(&model, "far_root").unwrap();
    let mut ws = Workspace::new(&model);
    let mut rng = Rng(3);
    let mut a = vec![0.0; model.nu()];
    for _ in 0..200 {
        let (t, q, u) = random_state(&model, &mut rng);
        for far in [1e3, 1e6] {
            let mut moved = q.clone();
            moved[0] += far;
            moved[1] -= 0.5 * far;
            code.interpret(t, &moved, &u, &mut a).unwrap();
            let e = backward_error(&model, &mut ws, t, &q, &u, &a);
            assert!(e <= 1e-14, "root {far:e} m away: backward error {e:e}");
        }
    }
}

/// Trees of every root kind on the ground, no free root at body 0: a
/// prismatic, a spherical, a planar, a prescribed revolute and a free root,
/// each placed off the ground's origin with a rotation, under gravity.
/// Each tree's reference point is its root joint's origin.
fn ground_roots(shift: [f64; 3]) -> Model {
    let at = |t: [f64; 3], r: [f64; 3]| {
        placement([t[0] + shift[0], t[1] + shift[1], t[2] + shift[2]], r)
    };
    let mut b = ModelBuilder::new();
    let slider = b
        .add_body(
            block("slider", 1.4, [0.1, 0.0, 0.05]),
            Parent::Ground,
            Joint::prismatic("slide", Vector3::new(0.0, 0.6, 0.8))
                .with_parent_placement(at([0.5, -0.3, 0.8], [0.2, -0.4, 0.3])),
        )
        .unwrap();
    b.add_body(
        block("slider_arm", 0.7, [0.2, 0.0, 0.0]),
        Parent::Body(slider),
        Joint::revolute("slider_hinge", Vector3::z())
            .with_parent_placement(placement([0.1, 0.0, 0.2], [0.0, 0.3, 0.0])),
    )
    .unwrap();
    b.add_body(
        block("ball", 0.9, [0.0, 0.1, -0.2]),
        Parent::Ground,
        Joint::spherical("socket").with_parent_placement(at([-0.7, 0.4, 1.1], [0.5, 0.1, -0.2])),
    )
    .unwrap();
    b.add_body(
        block("puck", 0.5, [0.03, -0.02, 0.0]),
        Parent::Ground,
        Joint::planar("table", Vector3::new(2.0, -1.0, 2.0).normalize())
            .with_parent_placement(at([0.2, 0.9, -0.4], [-0.3, 0.0, 0.6])),
    )
    .unwrap();
    let crank = b
        .add_body(
            block("crank", 1.1, [0.15, 0.0, 0.0]),
            Parent::Ground,
            Joint::revolute("crank_hinge", Vector3::x())
                .with_parent_placement(at([-0.2, -0.8, 0.6], [0.0, 0.4, 0.7]))
                .prescribed(Sinusoid {
                    amplitude: 0.4,
                    angular_frequency: 1.3,
                    phase: 0.2,
                    offset: 0.1,
                }),
        )
        .unwrap();
    b.add_body(
        block("crank_link", 0.4, [0.1, 0.05, 0.0]),
        Parent::Body(crank),
        Joint::revolute("crank_link_hinge", Vector3::y())
            .with_parent_placement(placement([0.3, 0.0, 0.0], [0.0, 0.0, 0.2])),
    )
    .unwrap();
    b.add_body(
        block("drifter", 0.8, [0.05, 0.05, -0.02]),
        Parent::Ground,
        Joint::free("drifter").with_parent_placement(at([1.2, 0.3, 0.5], [0.6, -0.2, 0.1])),
    )
    .unwrap();
    b.add_force(gravity());
    b.build().unwrap()
}

#[test]
fn roots_of_every_kind_on_the_ground_placed_off_the_origin() {
    check(&ground_roots([0.0; 3]), "ground_roots");
}

/// The root joints' placements translated by 1 km: a tree's reference
/// point is its root joint's origin, so the translation never enters the
/// equations, and the listing is the same, character for character.
#[test]
fn a_root_placement_translation_does_not_enter_the_generated_code() {
    let near = codegen::generate(&ground_roots([0.0; 3]), "ground_roots").unwrap();
    let far = codegen::generate(&ground_roots([1e3, -2e3, 5e2]), "ground_roots").unwrap();
    // Not `assert_eq!`: the listings are thousands of lines.
    assert!(
        near.rust("kane") == far.rust("kane"),
        "the Rust listings differ"
    );
    assert!(near.c_source() == far.c_source(), "the C listings differ");
}
