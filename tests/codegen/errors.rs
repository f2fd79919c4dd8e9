//! Unsupported inputs are typed errors naming the item.

use kane::codegen::{self, CodegenError};
use kane::gravity::CentralGravity;
use kane::motion::{FnMotion, MotionSample, Sinusoid, Sum};
use kane::{Body, BodyLoad, Joint, JointForce, ModelBuilder, Parent, SpringDamper};
use nalgebra::Vector3;
use std::sync::Arc;

fn arm() -> (ModelBuilder, kane::BodyId) {
    let mut b = ModelBuilder::new();
    let base = b
        .add_body(
            Body::cuboid("base", 2.0, Vector3::new(1.0, 0.5, 0.5)).unwrap(),
            Parent::Ground,
            Joint::free("base"),
        )
        .unwrap();
    (b, base)
}

#[test]
fn a_user_closure_motion_is_refused_naming_the_joint() {
    let (mut b, base) = arm();
    let motion = FnMotion::new(|t: f64| MotionSample {
        position: t,
        velocity: 1.0,
        acceleration: 0.0,
    });
    b.add_body(
        Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap(),
        Parent::Body(base),
        Joint::revolute("elbow", Vector3::z()).prescribed(motion),
    )
    .unwrap();
    let err = codegen::generate(&b.build().unwrap(), "arm").unwrap_err();
    assert!(
        matches!(&err, CodegenError::UnsupportedMotion { joint, .. } if joint == "elbow"),
        "{err}"
    );
    assert!(err.to_string().contains("elbow"));
    // A sum with one closure in it has no closed form either.
    let (mut b, base) = arm();
    let sum = Sum(vec![
        Arc::new(Sinusoid::new(0.1, 1.0)),
        Arc::new(FnMotion::new(|_t: f64| MotionSample::default())),
    ]);
    b.add_body(
        Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap(),
        Parent::Body(base),
        Joint::revolute("wrist", Vector3::z()).prescribed(sum),
    )
    .unwrap();
    let err = codegen::generate(&b.build().unwrap(), "arm").unwrap_err();
    assert!(
        matches!(&err, CodegenError::UnsupportedMotion { joint, .. } if joint == "wrist"),
        "{err}"
    );
}

/// Adds a force element to the arm (builder, base, rod).
type AddForce = Box<dyn Fn(&mut ModelBuilder, kane::BodyId, kane::BodyId)>;

#[test]
fn force_elements_without_a_closed_form_are_refused_naming_them() {
    let cases: Vec<(&str, AddForce)> = vec![
        (
            "JointForce",
            Box::new(|b, _, rod| {
                b.add_force(JointForce::new(rod, |_, _, _| 0.0));
            }),
        ),
        (
            "BodyLoad",
            Box::new(|b, base, _| {
                b.add_force(BodyLoad::constant(
                    base,
                    Vector3::zeros(),
                    Vector3::x(),
                    Vector3::zeros(),
                ));
            }),
        ),
        (
            "CentralGravity",
            Box::new(|b, _, _| {
                b.add_force(CentralGravity::new(3.986e14).unwrap());
            }),
        ),
    ];
    for (what, add) in cases {
        let (mut b, base) = arm();
        let rod = b
            .add_body(
                Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap(),
                Parent::Body(base),
                Joint::revolute("elbow", Vector3::z()),
            )
            .unwrap();
        b.add_force(SpringDamper {
            joint: rod,
            stiffness: 1.0,
            damping: 0.1,
            rest: 0.0,
        });
        add(&mut b, base, rod);
        let err = codegen::generate(&b.build().unwrap(), "arm").unwrap_err();
        match &err {
            CodegenError::UnsupportedForceElement {
                index: 1, element, ..
            } => {
                assert!(element.contains(what), "{what}: {element}");
            }
            other => panic!("{what}: {other}"),
        }
    }
}

#[test]
fn names_must_be_identifiers_of_both_languages() {
    let (b, _) = arm();
    let model = b.build().unwrap();
    for bad in [
        "",
        "Arm",
        "2arm",
        "_arm",
        "arm-1",
        "arm robot",
        "int",
        "fn",
        "ärm",
    ] {
        let err = codegen::generate(&model, bad).unwrap_err();
        assert!(
            matches!(&err, CodegenError::InvalidName { name, .. } if name == bad),
            "{bad}: {err}"
        );
    }
    assert!(codegen::generate(&model, "arm_2").is_ok());
}
