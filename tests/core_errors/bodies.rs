//! Invalid bodies name the body and the defect.

use super::*;

// ----- bodies ---------------------------------------------------------------------

#[test]
fn bad_mass_is_rejected_and_names_the_body() {
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for err in [
            Body::point_mass("probe", m).unwrap_err(),
            Body::new("probe", m, Vector3::zeros(), Matrix3::identity()).unwrap_err(),
            Body::cuboid("probe", m, Vector3::new(1.0, 1.0, 1.0)).unwrap_err(),
        ] {
            match err {
                BuildError::InvalidMass { body, mass } => {
                    assert_eq!(body, "probe");
                    assert!(
                        mass == m || (m.is_nan() && mass.is_nan()),
                        "mass {mass} for {m}"
                    );
                }
                other => panic!("mass {m}: expected InvalidMass, got {other:?}"),
            }
        }
    }
}

#[test]
fn bad_inertia_is_rejected_with_its_defect() {
    let cases = [
        // I_xy != I_yx by far more than round-off.
        (
            Matrix3::new(1.0, 0.2, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
            InertiaDefect::NotSymmetric,
        ),
        // Symmetric with an eigenvalue 1 - 1.2 = -0.2 < 0.
        (
            Matrix3::new(1.0, 1.2, 0.0, 1.2, 1.0, 0.0, 0.0, 0.0, 1.0),
            InertiaDefect::NegativePrincipalMoment,
        ),
        // Principal moments 1, 1, 2.5: 1 + 1 < 2.5.
        (
            Matrix3::from_diagonal(&Vector3::new(1.0, 2.5, 1.0)),
            InertiaDefect::TriangleInequality,
        ),
        (
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, f64::INFINITY)),
            InertiaDefect::NonFinite,
        ),
        (
            Matrix3::new(1.0, f64::NAN, 0.0, f64::NAN, 1.0, 0.0, 0.0, 0.0, 1.0),
            InertiaDefect::NonFinite,
        ),
    ];
    for (tensor, defect) in cases {
        let err = Body::new("rotor", 1.0, Vector3::zeros(), tensor).unwrap_err();
        assert_eq!(
            err,
            BuildError::InvalidInertia {
                body: "rotor".into(),
                defect
            }
        );
    }
    // A rotated, physical, full tensor (principal moments 0.3, 0.4, 0.5) passes.
    let r = *UnitQuaternion::from_euler_angles(0.4, 1.1, -0.3)
        .to_rotation_matrix()
        .matrix();
    let i = r * Matrix3::from_diagonal(&Vector3::new(0.3, 0.4, 0.5)) * r.transpose();
    assert!(Body::new("ok", 1.0, Vector3::zeros(), i).is_ok());
    // A thin rod is on the boundary of the triangle inequality (0 + I = I): valid.
    assert!(Body::slender_rod("rod", 1.0, 2.0, Vector3::new(1.0, 2.0, 3.0)).is_ok());
}

#[test]
fn bad_shape_and_centre_of_mass_are_invalid_parameters() {
    assert!(matches!(
        Body::slender_rod("rod", 1.0, -2.0, Vector3::x()),
        Err(BuildError::InvalidParameter { name: "length", ref context, .. }) if context.contains("rod")
    ));
    assert!(matches!(
        Body::point_mass("p", 1.0)
            .unwrap()
            .with_center_of_mass(Vector3::new(0.0, f64::INFINITY, 0.0)),
        Err(BuildError::InvalidParameter {
            name: "center_of_mass",
            ..
        })
    ));
}
