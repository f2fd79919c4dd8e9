//! URDF `<collision>` elements as contact geometry: ANYmal C's foot spheres
//! and base box are read on the bodies carrying their links, placed by the
//! link frame and the collision origin; its cylinders and meshes are
//! listed as skipped.
#![cfg(feature = "urdf")]

use kane::contact::{CompliantContact, HuntCrossley, RegularizedCoulomb, Shape};
use kane::urdf::{self, UrdfOptions};
use nalgebra::{Isometry3, Vector3};

const ANYMAL: &str = include_str!("data/urdf/anymal_c/anymal.urdf");

#[test]
fn anymal_feet_and_base_are_contact_geometry() {
    let robot = urdf::load_str(ANYMAL, &UrdfOptions::floating_base()).unwrap();
    let model = robot.clone().build().unwrap();
    let geometries = robot.contact_geometries(&model).unwrap();
    let spheres: Vec<_> = geometries
        .iter()
        .filter(|g| matches!(g.shape(), Shape::Sphere { radius } if *radius == 0.03))
        .collect();
    assert_eq!(spheres.len(), 4);
    for leg in ["LF", "RF", "LH", "RH"] {
        let foot = geometries
            .iter()
            .find(|g| g.name() == format!("{leg}_FOOT/0"))
            .unwrap_or_else(|| {
                panic!(
                    "{leg} foot in {:?}",
                    geometries.iter().map(|g| g.name()).collect::<Vec<_>>()
                )
            });
        // The file's `<origin xyz="0 0 0.0225"/>` in the foot link frame,
        // the foot link welded to the shank: on the shank's body.
        let frame = robot.link_frame(&format!("{leg}_FOOT")).unwrap();
        assert_eq!(foot.parent(), frame.parent);
        let expected = frame.pose * Isometry3::translation(0.0, 0.0, 0.0225);
        assert!((foot.pose().translation.vector - expected.translation.vector).norm() < 1e-15);
        assert_eq!(
            Some(foot.parent()),
            robot.link_frame(&format!("{leg}_SHANK")).map(|f| f.parent)
        );
    }
    // The base box: size 0.58 x 0.14 x 0.18 on the base.
    let base = geometries.iter().find(|g| g.name() == "base/0").unwrap();
    assert_eq!(
        base.shape(),
        &Shape::Box {
            half_extents: Vector3::new(0.29, 0.07, 0.09)
        }
    );
    let skipped = robot.skipped_collisions();
    assert!(
        skipped.iter().any(|s| s.starts_with("LF_FOOT: cylinder")),
        "{skipped:?}"
    );
    assert!(
        skipped
            .iter()
            .all(|s| s.contains(": cylinder") || s.contains(": mesh `"))
    );
    // Box against box pairs (base and hip boxes) are named, not silently
    // dropped.
    let contact = CompliantContact::new(
        geometries,
        HuntCrossley::new(1e5, 1.5, 0.5).unwrap(),
        RegularizedCoulomb::new(0.8, 1e-3).unwrap(),
    )
    .unwrap();
    assert!(!contact.unsupported_pairs().is_empty());
}
