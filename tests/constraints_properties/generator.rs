//! The generator makes what the properties need.

use super::*;

#[test]
fn the_generator_makes_both_loops_and_wheels() {
    // Guard for the properties: a case with a chain has a pinned loop.
    let spec = Spec {
        chain: vec![
            Link {
                mass: 1.0,
                dims: [0.1, 0.1, 0.3],
                vector: [0.0, 0.0, -0.5],
                rotation: [0.3, 0.1, 0.0],
            },
            Link {
                mass: 1.0,
                dims: [0.1, 0.1, 0.3],
                vector: [0.4, 0.0, -0.3],
                rotation: [0.0, 0.5, 0.2],
            },
        ],
        chassis_mass: 2.0,
        chassis_dims: [0.6, 0.4, 0.2],
        tilt: [0.1, 0.0, 0.0],
        wheels: vec![Wheel {
            radius: 0.3,
            mass: 1.0,
            at: [0.3, 0.2, 0.0],
            axle: [0.0, 1.0, 0.0],
        }],
        speeds: vec![1.0, -0.5, 0.3, 0.7, -1.2, 0.4],
    };
    let (model, set, y) = build(&spec);
    assert_eq!((set.rows(), set.holonomic_rows()), (6, 4));
    assert_eq!(model.nu(), 3 + 3 + 6 + 1);
    // `chain_points` (behind the straight-chain filter) is the model's
    // geometry: the joints at the links' origins, the tip at the pin.
    let mut ws = Workspace::new(&model);
    let (q, u) = y.split_at(model.nq());
    let kin = model.kinematics(&mut ws, 0.0, q, u).unwrap();
    let points = chain_points(&spec);
    for (i, p) in points.iter().enumerate().take(spec.chain.len()) {
        let id = model.body_id(&format!("link{i}")).unwrap();
        assert!((kin.origin(id).unwrap() - p).norm() < 1e-15, "joint {i}");
    }
    let tip = model.body_id("link1").unwrap();
    let at = kin.point_position(tip, &v3(spec.chain[1].vector)).unwrap();
    assert!((at - points[2]).norm() < 1e-15);
    assert!(pin_conditioning(&spec) > 10.0 * MIN_PIN_CONDITIONING);
}
