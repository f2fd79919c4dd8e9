//! The seed scenario integrated with the generated module gives the
//! generic path's trajectory within round-off at every output row, with the
//! same step sequence.

use kane::models::space_robot::{Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams};

#[test]
fn the_seed_run_with_generated_code_is_the_generic_run() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let options = SimulationOptions::default();
    let scenario = Scenario::seed();
    let generic = robot.simulate(&scenario, &options).unwrap();
    let generated = robot
        .simulate_generated_with_progress(&scenario, &options, &mut |_| {})
        .unwrap();
    assert_eq!(generic.samples.len(), 601);
    assert_eq!(generated.samples.len(), generic.samples.len());
    // 24,272 evaluations each: the same accepted and rejected steps.
    assert_eq!(
        generated.stats.rhs_evaluations,
        generic.stats.rhs_evaluations
    );
    assert_eq!(generated.stats.accepted_steps, generic.stats.accepted_steps);
    let mut worst = (0.0f64, 0.0f64);
    for (a, b) in generated.samples.iter().zip(&generic.samples) {
        assert_eq!(a.t, b.t);
        let dp = (a.position - b.position).norm() / b.position.norm().max(1.0);
        let dw = (a.angular_velocity - b.angular_velocity).norm() / b.angular_velocity.norm();
        let dq = (a.orientation.coords - b.orientation.coords).norm();
        worst.0 = worst.0.max(dp.max(dq));
        worst.1 = worst.1.max(dw);
    }
    println!(
        "seed run, generated vs generic: worst position/attitude {:.2e}, angular velocity {:.2e}",
        worst.0, worst.1
    );
    // Round-off (1e-14 per evaluation) grown over 300 s of an error-
    // controlled run: far below the run's own tolerance (rtol 1e-8).
    assert!(worst.0 <= 1e-10 && worst.1 <= 1e-10, "{worst:?}");
}

#[test]
fn another_robot_is_refused_with_a_typed_error() {
    let params = SpaceRobotParams {
        satellite_mass: 6.0,
        ..SpaceRobotParams::default()
    };
    let robot = SpaceRobot::new(&params).unwrap();
    let err = robot
        .simulate_generated_with_progress(
            &Scenario::seed(),
            &SimulationOptions::default(),
            &mut |_| {},
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            kane::Error::Codegen(kane::codegen::CodegenError::ModelMismatch { .. })
        ),
        "{err}"
    );
}
