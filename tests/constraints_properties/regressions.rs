//! Regressions the properties found.

use super::checks::{energy_is_conserved, kanes_equations_hold};
use super::*;

/// A wheel of the regression cases, axle along (x, 1, z).
fn wheel_at(radius: f64, mass: f64, at: [f64; 3], axle: [f64; 2]) -> Wheel {
    Wheel {
        radius,
        mass,
        at,
        axle: [axle[0], 1.0, axle[1]],
    }
}

/// Minimal failing inputs of the energy property (shrunk by proptest)
/// before the rolling disk formed n⊥ as a × (n × a): a chassis tips over,
/// its wheel comes within 1e-4 rad of lying flat, the contact height's
/// round-off grew to r ε / |n⊥| = 1e-12 m and the projector's Newton
/// iteration stalled above its 1e-12 (`AssemblyFailed` for `wheel0`). They
/// must pass, not be rejected as flat.
#[test]
fn regression_a_nearly_flat_wheel_is_projected_to_the_tolerance() {
    let cases = [
        Spec {
            chain: vec![],
            chassis_mass: 0.5,
            chassis_dims: [0.2; 3],
            tilt: [
                0.020439109904306696,
                0.04989806886026981,
                0.012989205541118815,
            ],
            wheels: vec![
                wheel_at(
                    0.21967887192298863,
                    0.2,
                    [
                        -0.02828774199311373,
                        -0.2169123606099359,
                        -0.32892457397023267,
                    ],
                    [-0.15505025050177695, 0.2817054493566988],
                ),
                wheel_at(
                    0.4048055140076966,
                    0.2,
                    [
                        -0.08851836356307981,
                        0.25831182120537316,
                        0.32386184906105736,
                    ],
                    [0.22263768205285342, 0.06633148404042126],
                ),
            ],
            speeds: vec![0.0; 6],
        },
        Spec {
            chain: vec![],
            chassis_mass: 4.425179140986553,
            chassis_dims: [0.302333637240158, 0.4242337070502482, 0.4070199868095578],
            tilt: [-0.1249555370789569, 0.0, 0.0],
            wheels: vec![wheel_at(
                0.2280870765582421,
                0.32353516167863416,
                [0.0, -0.4293971520361799, 0.2157373894912003],
                [0.23356370900262768, 0.0],
            )],
            speeds: vec![
                -1.630718538863206,
                0.0,
                0.0,
                1.9111499165078134,
                -1.9538946220090017,
                0.0,
            ],
        },
        Spec {
            chain: vec![],
            chassis_mass: 3.8275933750467734,
            chassis_dims: [0.2; 3],
            tilt: [
                0.30884302964415056,
                0.20274594683465383,
                -0.16938684631472442,
            ],
            wheels: vec![
                wheel_at(
                    0.3634529776351164,
                    0.2,
                    [
                        -0.3574490736255462,
                        0.39250180501572435,
                        -0.3986887694505386,
                    ],
                    [-0.1578710816289725, 0.09561541628183336],
                ),
                wheel_at(
                    0.29567861851990357,
                    0.2,
                    [-0.3826432705695725, -0.4677882958139106, 0.5090009502394582],
                    [-0.25663587284528744, 0.2873432198562624],
                ),
            ],
            speeds: vec![0.0; 6],
        },
    ];
    for (i, spec) in cases.iter().enumerate() {
        if let Err(e) = energy_is_conserved(spec) {
            panic!("case {i}: {e}");
        }
    }
}

/// The minimal input proptest reported as `Redundant { constraint: "pin",
/// row: 0, pivot: 0.0, t: 0.0 }`: shrinking a failing case moves the
/// chain's rotations and the links' off-axis components to zero, and a
/// chain straight along x cannot move its tip along x (the pin's x row is
/// zero). The library's error is right; the generator no longer makes it.
#[test]
fn regression_a_straight_chain_is_redundant_and_not_generated() {
    let link = |x: f64| Link {
        mass: 0.3,
        dims: [0.05; 3],
        vector: [x, 0.0, 0.0],
        rotation: [0.0; 3],
    };
    let spec = Spec {
        chain: vec![link(0.4), link(0.4)],
        chassis_mass: 0.5,
        chassis_dims: [0.2; 3],
        tilt: [0.0; 3],
        wheels: vec![wheel_at(0.15, 0.2, [0.0; 3], [0.0; 2])],
        speeds: vec![0.0; 6],
    };
    match try_build(&spec) {
        Err(kane::Error::Constraint(ConstraintError::Redundant { constraint, .. })) => {
            assert_eq!(constraint, "pin")
        }
        other => panic!("expected the pin to be redundant, got {:?}", other.err()),
    }
    assert_eq!(pin_conditioning(&spec), 0.0);
    assert!(pin_conditioning(&spec) < MIN_PIN_CONDITIONING);
}

/// A minimal failing input of the term-by-term property (shrunk by
/// proptest; seed 5 of 400 cases): two wheels on a tilted chassis, no
/// chain. One projection `u ← u − Aᵀ (A Aᵀ)⁻¹ (A u + b)` left a velocity
/// residual of 2e-13 (the normal equations square the rows' condition);
/// `project_speeds` refines once, which brings it to round-off.
#[test]
fn regression_projected_speeds_satisfy_the_constraints_to_round_off() {
    let spec = Spec {
        chain: vec![],
        chassis_mass: 0.5,
        chassis_dims: [0.2; 3],
        tilt: [
            -0.27975662796718803,
            -0.2895665635909675,
            0.22882455098987572,
        ],
        wheels: vec![
            wheel_at(
                0.15,
                0.2,
                [0.3721840274889713, -0.3753700166043334, 0.4795990392178392],
                [-0.28680032486835394, 0.0],
            ),
            wheel_at(
                0.15,
                0.2,
                [
                    0.09587378569832476,
                    -0.0324379574964866,
                    -0.5546716269591541,
                ],
                [0.0, 0.11689478834479987],
            ),
        ],
        speeds: vec![0.0, 1.9301965628288325, 0.0, 0.0, 0.0, 0.0],
    };
    if let Err(e) = kanes_equations_hold(&spec) {
        panic!("{e}");
    }
}
