//! The hand-built tree of the derivative tests: every joint kind, a
//! prescribed joint, spring-dampers and gravity, non-trivial placements.

use kane::motion::Sinusoid;
use kane::{Body, Joint, Model, ModelBuilder, Parent, SpringDamper, UniformGravity};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

/// The time of the evaluations (the elbow's prescribed motion is at 0.3 s).
pub const T: f64 = 0.3;

pub fn body(name: &str, m: f64, c: [f64; 3], i: [f64; 6]) -> Body {
    let inertia = Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]);
    Body::new(name, m, Vector3::from(c), inertia).unwrap()
}

pub fn placement(t: [f64; 3], r: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(t)),
        UnitQuaternion::from_scaled_axis(Vector3::from(r)),
    )
}

/// The tree, with or without a free root (fixed base otherwise).
pub fn tree(free_root: bool) -> Model {
    tree_builder(free_root).build().unwrap()
}

pub fn tree_builder(free_root: bool) -> ModelBuilder {
    let mut b = ModelBuilder::new();
    let root_joint = if free_root {
        Joint::free("root")
    } else {
        Joint::revolute("root", Vector3::new(0.2, 0.3, 1.0))
    };
    let base = b
        .add_body(
            body(
                "base",
                3.0,
                [0.1, -0.05, 0.02],
                [0.3, 0.4, 0.5, 0.01, -0.02, 0.03],
            ),
            Parent::Ground,
            root_joint.with_parent_placement(placement([0.1, 0.2, 0.3], [0.1, -0.2, 0.3])),
        )
        .unwrap();
    let arm = b
        .add_body(
            body(
                "arm",
                1.2,
                [0.3, 0.02, -0.01],
                [0.02, 0.1, 0.11, 0.001, 0.002, -0.003],
            ),
            base,
            Joint::revolute("shoulder", Vector3::new(0.0, 1.0, 0.2))
                .with_parent_placement(placement([0.2, 0.0, 0.1], [0.3, 0.1, 0.0]))
                .with_child_placement(placement([-0.05, 0.01, 0.0], [0.0, 0.2, -0.1])),
        )
        .unwrap();
    let fore = b
        .add_body(
            body(
                "fore",
                0.8,
                [0.25, 0.0, 0.03],
                [0.02, 0.05, 0.06, 0.0, 0.001, 0.0],
            ),
            arm,
            Joint::revolute("elbow", Vector3::new(0.1, 0.0, 1.0))
                .with_parent_placement(placement([0.6, 0.0, 0.0], [0.0, 0.0, 0.4]))
                .prescribed(Sinusoid::new(0.7, 1.3)),
        )
        .unwrap();
    let slider = b
        .add_body(
            body(
                "slider",
                0.5,
                [0.0, 0.05, 0.0],
                [0.004, 0.003, 0.005, 0.0, 0.0, 0.0005],
            ),
            fore,
            Joint::prismatic("slide", Vector3::new(1.0, 0.2, -0.1))
                .with_parent_placement(placement([0.4, 0.05, 0.0], [0.2, 0.0, 0.1])),
        )
        .unwrap();
    b.add_body(
        body(
            "hand",
            0.3,
            [0.02, 0.03, 0.05],
            [0.0025, 0.003, 0.0015, 0.0002, 0.0, 0.0001],
        ),
        slider,
        Joint::spherical("wrist")
            .with_parent_placement(placement([0.1, 0.0, 0.05], [0.0, 0.3, 0.0]))
            .with_child_placement(placement([0.0, 0.02, 0.03], [0.1, 0.0, 0.2])),
    )
    .unwrap();
    let cart = b
        .add_body(
            body(
                "cart",
                0.9,
                [0.05, 0.02, -0.03],
                [0.01, 0.012, 0.014, 0.001, 0.0, 0.0],
            ),
            base,
            Joint::planar("table", Vector3::new(0.1, 0.2, 1.0))
                .with_parent_placement(placement([-0.2, 0.1, 0.0], [0.0, 0.1, 0.2])),
        )
        .unwrap();
    b.add_body(
        body(
            "drone",
            0.4,
            [0.01, -0.02, 0.04],
            [0.003, 0.004, 0.005, 0.0001, 0.0002, 0.0],
        ),
        cart,
        Joint::free("tether")
            .with_parent_placement(placement([0.1, 0.3, -0.1], [0.2, 0.1, 0.0]))
            .with_child_placement(placement([0.02, 0.0, 0.01], [0.0, -0.1, 0.3])),
    )
    .unwrap();
    b.add_force(UniformGravity {
        acceleration: Vector3::new(0.3, -0.5, -9.81),
    });
    b.add_force(SpringDamper {
        joint: arm,
        stiffness: 40.0,
        damping: 1.5,
        rest: 0.2,
    });
    b.add_force(SpringDamper {
        joint: slider,
        stiffness: 15.0,
        damping: 0.7,
        rest: -0.1,
    });
    b
}

/// A state away from every symmetry: `q = q_neutral ⊕ ξ` with a fixed ξ.
pub fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let nu = model.nu();
    let mut q = model.neutral_q();
    let xi: Vec<f64> = (0..nu)
        .map(|i| 0.4 * (1.7 * i as f64 + 0.3).sin())
        .collect();
    model.retract(&mut q, &xi).unwrap();
    let u = (0..nu)
        .map(|i| 0.9 * (2.3 * i as f64 + 1.1).cos())
        .collect();
    let udot = (0..nu).map(|i| (0.7 * i as f64 - 0.4).sin()).collect();
    (q, u, udot)
}
