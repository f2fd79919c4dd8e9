//! Rotational inertia checks at build time.

use super::*;

/// Builds `body` on `joint` (to the ground, or behind a healthy free base).
fn build_one(body: Body, joint: Joint, behind_a_base: bool) -> Result<Model, BuildError> {
    let mut b = ModelBuilder::new();
    let parent = if behind_a_base {
        Parent::Body(b.add_body(
            Body::sphere("base", 2.0, 0.3)?,
            Parent::Ground,
            Joint::free("float"),
        )?)
    } else {
        Parent::Ground
    };
    b.add_body(body, parent, joint)?;
    b.build()
}

#[test]
fn zero_rotational_inertia_on_a_rotating_joint_is_refused_at_build() {
    let rod = || Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap();
    let end_rod = || {
        rod()
            .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0))
            .unwrap()
    };
    let off = |b: Body| b.with_center_of_mass(Vector3::new(0.0, 0.4, 0.0)).unwrap();
    let refused = [
        // (body, joint, the body-frame axis with no inertia)
        (
            Body::sphere("rod", 1.0, 0.0).unwrap(),
            Joint::free("j"),
            None,
        ),
        (rod(), Joint::free("j"), Some(Vector3::x())),
        // A point mass is singular on a free joint even off its origin: a
        // rotation with the opposite translation leaves it still.
        (
            off(Body::point_mass("rod", 1.0).unwrap()),
            Joint::free("j"),
            None,
        ),
        (
            Body::point_mass("rod", 1.0).unwrap(),
            Joint::spherical("j"),
            None,
        ),
        // Off the ball's centre, only the line through both is singular.
        (
            off(Body::point_mass("rod", 1.0).unwrap()),
            Joint::spherical("j"),
            Some(Vector3::y()),
        ),
        (end_rod(), Joint::spherical("j"), Some(Vector3::x())),
        (
            end_rod(),
            Joint::revolute("j", Vector3::x()),
            Some(Vector3::x()),
        ),
        (
            Body::point_mass("rod", 1.0).unwrap(),
            Joint::revolute("j", Vector3::z()),
            Some(Vector3::z()),
        ),
        // The axis of a child placement turned by 90 degrees about z: the
        // joint's y axis is the body's x axis, the rod's own.
        (
            end_rod(),
            Joint::revolute("j", Vector3::y()).with_child_placement(Isometry3::rotation(
                Vector3::z() * std::f64::consts::FRAC_PI_2,
            )),
            Some(Vector3::x()),
        ),
    ];
    for (i, (body, joint, axis)) in refused.into_iter().enumerate() {
        for behind in [false, true] {
            let err = build_one(body.clone(), joint.clone(), behind).unwrap_err();
            let BuildError::SingularJointInertia {
                body: ref b,
                joint: ref j,
                axis: a,
            } = err
            else {
                panic!("case {i}: {err:?}");
            };
            assert_eq!((b.as_str(), j.as_str()), ("rod", "j"), "case {i}");
            if let Some(expected) = axis {
                let a = Vector3::from(a);
                assert!(a.cross(&expected).norm() < 1e-9, "case {i}: {a:?}");
            }
        }
    }
    let accepted = [
        (
            off(Body::point_mass("rod", 1.0).unwrap()),
            Joint::revolute("j", Vector3::z()),
        ),
        (end_rod(), Joint::revolute("j", Vector3::z())),
        (end_rod(), Joint::prismatic("j", Vector3::x())),
        (
            Body::point_mass("rod", 1.0).unwrap(),
            Joint::prismatic("j", Vector3::x()),
        ),
        (Body::point_mass("rod", 1.0).unwrap(), Joint::fixed("j")),
        (
            Body::point_mass("rod", 1.0).unwrap(),
            Joint::revolute("j", Vector3::z()).prescribed(Sinusoid::new(0.1, 1.0)),
        ),
        (Body::sphere("rod", 1.0, 0.1).unwrap(), Joint::free("j")),
    ];
    for (i, (body, joint)) in accepted.into_iter().enumerate() {
        assert!(build_one(body, joint, true).is_ok(), "accepted case {i}");
    }
}

#[test]
fn welded_children_count_and_moving_children_defer_the_check() {
    // A free rod is singular about its axis, but not once a point mass is
    // welded off that axis.
    let rod = Body::slender_rod("rod", 1.0, 1.0, Vector3::x()).unwrap();
    let weld = |b: &mut ModelBuilder, parent, at: Vector3<f64>| {
        b.add_body(
            Body::point_mass("tip", 0.1).unwrap(),
            parent,
            Joint::fixed("weld").with_parent_placement(Isometry3::translation(at.x, at.y, at.z)),
        )
        .unwrap();
    };
    let mut b = ModelBuilder::new();
    let r = b
        .add_body(rod.clone(), Parent::Ground, Joint::free("float"))
        .unwrap();
    weld(&mut b, r, Vector3::new(0.5, 0.2, 0.0));
    b.build().unwrap();
    // Welded on the axis: still singular, and refused naming the rod.
    let mut b = ModelBuilder::new();
    let r = b
        .add_body(rod.clone(), Parent::Ground, Joint::free("float"))
        .unwrap();
    weld(&mut b, r, Vector3::new(0.5, 0.0, 0.0));
    assert!(matches!(
        b.build(),
        Err(BuildError::SingularJointInertia { ref body, ref joint, .. }) if body == "rod" && joint == "float"
    ));
    // A moving child: not decided at build time (the child may supply the
    // inertia), so build() accepts and the evaluation decides.
    let mut b = ModelBuilder::new();
    let r = b
        .add_body(rod, Parent::Ground, Joint::free("float"))
        .unwrap();
    b.add_body(
        Body::sphere("ball", 0.1, 0.05).unwrap(),
        r,
        Joint::revolute("hinge", Vector3::z())
            .with_parent_placement(Isometry3::translation(0.5, 0.0, 0.0)),
    )
    .unwrap();
    let model = b.build().unwrap();
    let mut ws = Workspace::new(&model);
    let u = [0.0; 7];
    assert!(
        model
            .udot(&mut ws, 0.0, &model.neutral_q(), &u, &mut [0.0; 7])
            .is_ok()
    );
}
