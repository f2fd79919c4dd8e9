//! Model building errors.

use super::*;

// ----- model building ------------------------------------------------------------------

#[test]
fn zero_or_nan_joint_axis_is_rejected() {
    let axes = [
        Vector3::zeros(),
        Vector3::new(f64::NAN, 0.0, 1.0),
        Vector3::new(0.0, f64::INFINITY, 0.0),
    ];
    for axis in axes {
        for joint in [
            Joint::revolute("hinge", axis),
            Joint::prismatic("hinge", axis),
        ] {
            let mut b = ModelBuilder::new();
            let err = b
                .add_body(Body::point_mass("p", 1.0).unwrap(), Parent::Ground, joint)
                .unwrap_err();
            match err {
                BuildError::InvalidAxis { joint, axis: got } => {
                    assert_eq!(joint, "hinge");
                    for (g, w) in got.iter().zip(axis.iter()) {
                        assert!(
                            g == w || (g.is_nan() && w.is_nan()),
                            "axis {got:?} vs {axis:?}"
                        );
                    }
                }
                other => panic!("axis {axis:?}: expected InvalidAxis, got {other:?}"),
            }
        }
    }
}

#[test]
fn parent_from_a_bigger_model_is_foreign() {
    // Body 2 of a 3-body model: an id of another model, refused as such (it
    // was reported as an unknown index before ids were tagged).
    let big = test_model();
    let foreign = big.body_id("hand").unwrap();
    assert_eq!(foreign.index(), 2);
    let mut b = ModelBuilder::new();
    b.add_body(
        Body::point_mass("root", 1.0).unwrap(),
        Parent::Ground,
        Joint::spherical("j0"),
    )
    .unwrap();
    let err = b
        .add_body(
            Body::point_mass("leaf", 1.0).unwrap(),
            foreign,
            Joint::revolute("j1", Vector3::x()),
        )
        .unwrap_err();
    assert!(
        matches!(err, BuildError::ForeignBody { index: 2, .. }),
        "{err:?}"
    );
}

#[test]
fn duplicate_body_name_is_rejected() {
    let mut b = ModelBuilder::new();
    let a = b
        .add_body(
            Body::point_mass("twin", 1.0).unwrap(),
            Parent::Ground,
            Joint::spherical("j0"),
        )
        .unwrap();
    let err = b
        .add_body(
            Body::point_mass("twin", 2.0).unwrap(),
            a,
            Joint::revolute("j1", Vector3::x()),
        )
        .unwrap_err();
    assert_eq!(
        err,
        BuildError::DuplicateName {
            name: "twin".into()
        }
    );
}

#[test]
fn prescribed_motion_on_a_multi_dof_or_fixed_joint_is_rejected() {
    for joint in [Joint::free("f"), Joint::spherical("s"), Joint::fixed("w")] {
        let name = joint.name().to_owned();
        let mut b = ModelBuilder::new();
        let err = b
            .add_body(
                Body::point_mass("p", 1.0).unwrap(),
                Parent::Ground,
                joint.prescribed(Sinusoid::new(0.1, 1.0)),
            )
            .unwrap_err();
        assert_eq!(err, BuildError::PrescribedMultiDof { joint: name });
    }
}

#[test]
fn empty_model_and_non_finite_placement() {
    assert_eq!(
        ModelBuilder::new().build().unwrap_err(),
        BuildError::EmptyModel
    );
    let mut b = ModelBuilder::new();
    let err = b
        .add_body(
            Body::point_mass("p", 1.0).unwrap(),
            Parent::Ground,
            Joint::revolute("hinge", Vector3::z()).with_parent_placement(Isometry3::translation(
                f64::NAN,
                0.0,
                0.0,
            )),
        )
        .unwrap_err();
    assert!(
        matches!(err, BuildError::InvalidParameter { name: "parent_placement", ref context, .. } if context.contains("hinge")),
        "{err:?}"
    );
}
