//! Space robot cases, summaries and serialization.

use super::*;

#[test]
fn case_summary_agrees_with_simulate() {
    let mut case = SpaceRobotCase::seed();
    case.params.green_arm_mass = Some(2.0);
    let opts = SimulationOptions::default();
    let summary = case.run(&opts).unwrap();
    let robot = SpaceRobot::new(&case.params).unwrap();
    let trajectory = robot.simulate(&case.scenario, &opts).unwrap();
    let last = trajectory.samples.last().unwrap();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    sample_bits(&summary.final_state, &mut a);
    sample_bits(last, &mut b);
    assert_eq!(a, b);
    assert_eq!(summary.samples, trajectory.samples.len());
    assert_eq!(summary.stats, trajectory.stats);
    assert_eq!(
        summary.angular_momentum_drift.to_bits(),
        trajectory.angular_momentum_drift().to_bits()
    );
    assert_eq!(
        summary.linear_momentum_drift.to_bits(),
        trajectory.linear_momentum_drift().to_bits()
    );
    assert_eq!(
        summary.attitude_change,
        kane::attitude::rotation_angle_between(
            &case.scenario.initial_orientation,
            &last.orientation
        )
    );
    assert!(summary.attitude_change > 0.1, "the robot tumbles");
    // The drive torques from the public API at each sample's state (q
    // rebuilt from the sample: satellite position, its quaternion; u from
    // its rates). The rebuilt state equals the integrated one to round-off
    // of the quaternion's normalization, so the maxima agree to 1e-12
    // relative.
    let model = robot.model();
    let mut ws = kane::Workspace::new(model);
    let (mut max_y, mut max_g) = (0.0f64, 0.0f64);
    for s in &trajectory.samples {
        let o = s.orientation.quaternion();
        let q = [s.position.x, s.position.y, s.position.z, o.w, o.i, o.j, o.k];
        let u = [
            s.velocity.x,
            s.velocity.y,
            s.velocity.z,
            s.angular_velocity.x,
            s.angular_velocity.y,
            s.angular_velocity.z,
        ];
        for d in model.dynamics(&mut ws, s.t, &q, &u).unwrap().drive_forces() {
            if d.body == robot.yellow_arm() {
                max_y = max_y.max(d.force.abs());
            } else {
                assert_eq!(d.body, robot.green_arm());
                max_g = max_g.max(d.force.abs());
            }
        }
    }
    assert!((summary.max_yellow_drive_torque - max_y).abs() <= 1e-12 * max_y);
    assert!((summary.max_green_drive_torque - max_g).abs() <= 1e-12 * max_g);
    assert!(max_y > 0.0 && max_g > 0.0);
}

#[test]
fn arm_parameters_default_to_the_seeds_rule_and_scaling_every_mass_changes_no_motion() {
    let opts = options(
        Method::Rk45 {
            rtol: 1e-10,
            atol: 1e-12,
        },
        30.0,
    );
    let seed = SpaceRobotCase::seed().run(&opts).unwrap();
    // Explicit M/4 and L are the defaults, bit for bit.
    let mut explicit = SpaceRobotCase::seed();
    explicit.params.yellow_arm_mass = Some(5.0 / 4.0);
    explicit.params.green_arm_mass = Some(5.0 / 4.0);
    explicit.params.yellow_arm_length = Some(1.0);
    explicit.params.green_arm_length = Some(1.0);
    assert_eq!(
        summary_bits(&explicit.run(&opts).unwrap()),
        summary_bits(&seed)
    );
    // Every mass times 3: the same motion (to the integration tolerance:
    // the equations scale exactly, their round-off does not), momenta and
    // torques times 3.
    let mut heavy = SpaceRobotCase::seed();
    heavy.params.satellite_mass = 15.0;
    let heavy = heavy.run(&opts).unwrap();
    let (a, b) = (&heavy.final_state, &seed.final_state);
    assert!((a.position - b.position).norm() < 1e-6);
    assert!(kane::attitude::rotation_angle_between(&a.orientation, &b.orientation) < 1e-7);
    assert!((a.angular_momentum - 3.0 * b.angular_momentum).norm() < 1e-8);
    assert!((heavy.max_yellow_drive_torque - 3.0 * seed.max_yellow_drive_torque).abs() < 1e-8);
    // A heavier arm alone changes the motion.
    let mut ratio = SpaceRobotCase::seed();
    ratio.params.yellow_arm_mass = Some(2.5);
    let ratio = ratio.run(&opts).unwrap();
    assert!((ratio.attitude_change - seed.attitude_change).abs() > 1e-3);
}

#[cfg(feature = "serde")]
#[test]
fn cases_summaries_and_outcomes_serialize() {
    let mut case = SpaceRobotCase::seed();
    case.params.green_arm_length = Some(1.0 + 1.0 / 3.0);
    let text = serde_json::to_string(&case).unwrap();
    let back: SpaceRobotCase = serde_json::from_str(&text).unwrap();
    assert_eq!(back, case);
    // Parameters written before the arm fields existed still read.
    let old = r#"{"satellite_mass":5.0,"length":1.0,"yellow_amplitude":0.3,
        "yellow_frequency":1.5,"green_amplitude":-0.17,"green_frequency":0.8}"#;
    let params: SpaceRobotParams = serde_json::from_str(old).unwrap();
    assert_eq!(params.yellow_arm_mass, None);
    let opts = options(Method::Rk4 { dt: 0.05 }, 1.0);
    let mut cases = vec![case, case];
    cases[1].params.length = -1.0;
    let outcomes = run_cases(&Batch::new().threads(Some(2)), &cases, &opts).unwrap();
    let rows = serde_json::to_value(&outcomes).unwrap();
    assert_eq!(rows[0]["status"], "ok");
    assert!(rows[0]["error"].is_null());
    assert!(rows[0]["wall_time_s"].as_f64().unwrap() >= 0.0);
    let summary: CaseSummary = serde_json::from_value(rows[0]["value"].clone()).unwrap();
    assert_eq!(
        summary_bits(&summary),
        summary_bits(outcomes[0].value().unwrap())
    );
    assert_eq!(rows[1]["status"], "failed");
    assert!(rows[1]["error"].as_str().unwrap().contains("length"));
    assert!(rows[1]["value"].is_null());
}
