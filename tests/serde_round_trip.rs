//! The `serde` feature: the space robot's value types survive a JSON round
//! trip bit for bit, quaternions are written scalar-first, and malformed
//! input (a non-unit quaternion, an unknown field) is refused.
//!
//! Run with `cargo test --release --features serde`.
#![cfg(feature = "serde")]

use kane::models::space_robot::{
    Method, Sample, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams,
};

/// `value` through JSON text and back.
fn round_trip<T: serde::Serialize + serde::de::DeserializeOwned>(value: &T) -> T {
    let text = serde_json::to_string(value).unwrap();
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn inputs_round_trip_exactly() {
    let params = SpaceRobotParams {
        satellite_mass: 5.0 + 1.0 / 3.0,
        ..SpaceRobotParams::default()
    };
    assert_eq!(round_trip(&params), params);
    let scenario = Scenario::seed();
    assert_eq!(round_trip(&scenario), scenario);
    for method in [
        Method::Rk45 {
            rtol: 1e-8,
            atol: 1e-10,
        },
        Method::Dop853 {
            rtol: 1e-12,
            atol: 1e-14,
        },
        Method::Radau {
            rtol: 1e-6,
            atol: 1e-9,
        },
        Method::Rk4 { dt: 0.01 },
    ] {
        let options = SimulationOptions {
            method,
            t_end: 12.5,
            output_dt: 0.1,
        };
        assert_eq!(round_trip(&options), options);
    }
}

#[test]
fn samples_of_a_run_round_trip_exactly() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let options = SimulationOptions {
        t_end: 5.0,
        ..SimulationOptions::default()
    };
    let trajectory = robot.simulate(&Scenario::seed(), &options).unwrap();
    assert_eq!(trajectory.samples.len(), 11);
    let text = serde_json::to_string(&trajectory.samples).unwrap();
    let back: Vec<Sample> = serde_json::from_str(&text).unwrap();
    // PartialEq on every field, the quaternion's four numbers included.
    assert_eq!(back, trajectory.samples);
}

#[test]
fn the_json_form_is_documented_and_scalar_first() {
    let scenario = Scenario::seed();
    let value = serde_json::to_value(scenario).unwrap();
    let q = scenario.initial_orientation.quaternion();
    assert_eq!(
        value["initial_orientation"],
        serde_json::json!([q.w, q.i, q.j, q.k])
    );
    assert_eq!(
        value["initial_position"],
        serde_json::json!([5681e3, 3161e3, 4437e3])
    );
    let options = serde_json::to_value(SimulationOptions::default()).unwrap();
    assert_eq!(
        options["method"],
        serde_json::json!({"rk45": {"rtol": 1e-8, "atol": 1e-10}})
    );
    let rk4: Method = serde_json::from_str(r#"{"rk4": {"dt": 0.02}}"#).unwrap();
    assert_eq!(rk4, Method::Rk4 { dt: 0.02 });
    let radau: Method = serde_json::from_str(r#"{"radau": {"rtol": 1e-6, "atol": 1e-9}}"#).unwrap();
    assert_eq!(
        radau,
        Method::Radau {
            rtol: 1e-6,
            atol: 1e-9
        }
    );
}

/// The seed scenario's JSON with its quaternion replaced by `q`.
fn scenario_with_quaternion(q: [f64; 4]) -> String {
    let mut value = serde_json::to_value(Scenario::seed()).unwrap();
    value["initial_orientation"] = serde_json::json!(q);
    value.to_string()
}

#[test]
fn quaternions_must_be_unit() {
    // Twice a unit quaternion, and zero: refused, naming the norm.
    for q in [[2.0, 0.0, 0.0, 0.0], [0.0; 4]] {
        let e = serde_json::from_str::<Scenario>(&scenario_with_quaternion(q)).unwrap_err();
        assert!(e.to_string().contains("has norm"), "{e}");
    }
    // Ten significant digits (|q| − 1 of order 1e-10): accepted and
    // renormalized.
    let r = std::f64::consts::FRAC_1_SQRT_2;
    // As typed in a file: a quarter turn about z to ten digits.
    let short: [f64; 4] = serde_json::from_str("[0.7071067812, 0, 0, 0.7071067812]").unwrap();
    let s: Scenario = serde_json::from_str(&scenario_with_quaternion(short)).unwrap();
    let q = s.initial_orientation.quaternion();
    assert!((q.norm() - 1.0).abs() <= 2.0 * f64::EPSILON);
    assert!((q.w - r).abs() < 1e-15 && (q.k - r).abs() < 1e-15, "{q:?}");
    // 1e-8 off unit: refused.
    let off = [1.0 + 1e-8, 0.0, 0.0, 0.0];
    assert!(serde_json::from_str::<Scenario>(&scenario_with_quaternion(off)).is_err());
}

#[test]
fn unknown_fields_are_refused() {
    // A misspelt key must not fall back silently to nothing.
    let e = serde_json::from_str::<SpaceRobotParams>(
        r#"{"satellite_mass": 5, "length": 1, "yellow_amplitude": 0.3,
            "yellow_frequency": 1.5, "green_amplitude": -0.17,
            "green_frequency": 0.8, "green_frequncy": 0.9}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("green_frequncy"), "{e}");
    let e = serde_json::from_str::<Method>(r#"{"rk4": {"dt": 0.1, "rtol": 1e-6}}"#).unwrap_err();
    assert!(e.to_string().contains("rtol"), "{e}");
}

#[test]
fn ode_options_and_solutions_round_trip_exactly() {
    use kane::ode::{
        AbsTol, Dop853Options, Dopri5Options, FnSystem, Integrator, Output, PiController, Rk4Step,
        Rk45, StepOptions, Tolerances,
    };
    let tol = Tolerances {
        rtol: 1e-9,
        atol: AbsTol::PerComponent(vec![1e-12, 1.0 / 3.0]),
    };
    assert_eq!(round_trip(&tol), tol);
    let controller = PiController {
        beta: 0.0,
        ..PiController::default()
    };
    assert_eq!(round_trip(&controller), controller);
    let dopri = Dopri5Options {
        step: StepOptions {
            tol: tol.clone(),
            ..Dopri5Options::default().step
        },
        ..Dopri5Options::default()
    };
    assert_eq!(round_trip(&dopri), dopri);
    let ode45 = kane::ode::Ode45Options {
        max_step: Some(0.25),
        ..kane::ode::Ode45Options::default()
    };
    assert_eq!(round_trip(&ode45), ode45);
    let dop853 = Dop853Options::default();
    assert_eq!(round_trip(&dop853), dop853);
    let radau = kane::ode::Radau5Options::with_tol(tol.clone())
        .with_jacobian_refresh(kane::ode::JacobianRefresh::WhenSlow { rate: 0.0 });
    assert_eq!(round_trip(&radau), radau);
    // Options written before the refresh rule existed read as SciPy's rule.
    let mut old = serde_json::to_value(&radau).unwrap();
    old.as_object_mut().unwrap().remove("jacobian_refresh");
    let back: kane::ode::Radau5Options = serde_json::from_value(old).unwrap();
    assert_eq!(back.jacobian_refresh, kane::ode::JacobianRefresh::default());
    // And without the Newton test, as SciPy's; Hairer and Wanner's survives
    // the trip under its name, and an unknown name is refused.
    let hw = radau
        .clone()
        .with_newton_convergence(kane::ode::NewtonConvergence::HairerWanner);
    assert_eq!(round_trip(&hw), hw);
    let mut text = serde_json::to_value(&hw).unwrap();
    assert_eq!(text["newton_convergence"], "HairerWanner");
    text.as_object_mut().unwrap().remove("newton_convergence");
    let back_hw: kane::ode::Radau5Options = serde_json::from_value(text.clone()).unwrap();
    assert_eq!(
        back_hw.newton_convergence,
        kane::ode::NewtonConvergence::Scipy
    );
    text.as_object_mut()
        .unwrap()
        .insert("newton_convergence".into(), "Hairer".into());
    assert!(serde_json::from_value::<kane::ode::Radau5Options>(text).is_err());
    let every = radau
        .clone()
        .with_jacobian_refresh(kane::ode::JacobianRefresh::EveryStep);
    assert_eq!(round_trip(&every), every);
    assert_eq!(back.step, every.step);
    // A misspelt key is refused, not read as the default rule.
    let mut typo = serde_json::to_value(&radau).unwrap();
    let rule = typo
        .as_object_mut()
        .unwrap()
        .remove("jacobian_refresh")
        .unwrap();
    typo.as_object_mut()
        .unwrap()
        .insert("jacobian_refesh".into(), rule);
    let e = serde_json::from_value::<kane::ode::Radau5Options>(typo).unwrap_err();
    assert!(e.to_string().contains("jacobian_refesh"), "{e}");
    // A rule read from a file is validated where the stepper is made.
    let bad: kane::ode::Radau5Options = serde_json::from_value(serde_json::json!({
        "step": serde_json::to_value(&radau.step).unwrap(),
        "jacobian_refresh": {"WhenSlow": {"rate": -1.0}},
    }))
    .unwrap();
    assert!(matches!(
        kane::ode::Radau5::new(2, bad),
        Err(kane::ode::OdeError::InvalidJacobianRefresh { rate }) if rate == -1.0
    ));
    for step in [Rk4Step::Size(0.01), Rk4Step::Steps(100)] {
        assert_eq!(round_trip(&step), step);
    }
    let output = Output::Times(vec![0.5, 1.0 / 3.0 + 1.0]);
    assert_eq!(round_trip(&output), output);

    // A solution of y' = -y: every recorded value, the statistics and the
    // termination survive; the dense output is not serialized.
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
    let mut stepper = Rk45::new(1, Dopri5Options::default()).unwrap();
    let solution = Integrator::new()
        .output(Output::Steps)
        .keep_dense_output()
        .run(&mut sys, &mut stepper, 0.0, &[1.0], 2.0)
        .unwrap();
    assert!(solution.dense.is_some());
    let back = round_trip(&solution);
    assert!(back.dense.is_none());
    assert_eq!(
        kane::ode::Solution {
            dense: None,
            ..solution.clone()
        },
        back
    );
    assert_eq!(round_trip(&solution.stats), solution.stats);
}
