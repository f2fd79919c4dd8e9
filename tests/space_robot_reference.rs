//! The space robot against an independent formulation (scripts/space_robot_reference.py:
//! Newton-Euler momentum balance, itself cross-checked against SymPy's KanesMethod).

use kane::Workspace;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};

fn reference_rows() -> Vec<Vec<f64>> {
    let text = include_str!("data/space_robot_udot_reference.csv");
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

#[test]
fn udot_matches_the_independent_newton_euler_formulation() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let mut ws = Workspace::new(model);
    let base = Scenario::seed().initial_q();
    let rows = reference_rows();
    assert_eq!(rows.len(), 20);
    let mut worst: f64 = 0.0;
    for row in &rows {
        let t = row[0];
        let q = [base[0], base[1], base[2], row[1], row[2], row[3], row[4]];
        let u = &row[5..11];
        let mut udot = [0.0; 6];
        model.udot(&mut ws, t, &q, u, &mut udot).unwrap();
        for i in 0..6 {
            let want = row[11 + i];
            let err = (udot[i] - want).abs() / want.abs().max(1.0);
            worst = worst.max(err);
        }
    }
    println!("worst relative deviation {worst:e}");
    // Both sides are double-precision evaluations of O(1) quantities by
    // different formulations (the reference's three agree to 7e-15); 1e-13
    // leaves room for round-off only, not for any modelling difference.
    assert!(worst < 1e-13, "worst relative deviation {worst:e}");
}
