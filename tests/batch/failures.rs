//! Failing cases, bad parameters and panics are per-case outcomes.

use super::*;

#[test]
fn a_failing_case_is_that_cases_error_and_the_others_succeed() {
    // y0 = 2 diverges before t = 1 (the solution 2 / (1 − 2t) blows up at
    // 0.5); y0 = −1 panics in the closure; the rest are finite on [0, 1].
    let y0s = [0.5, 2.0, 0.25, -1.0, 0.1, 0.0];
    let problems: Vec<InitialValue> = y0s
        .iter()
        .map(|&y0| InitialValue {
            t0: 0.0,
            y0: vec![y0],
            t_end: 1.0,
        })
        .collect();
    for threads in THREADS {
        let outcomes = Batch::new()
            .threads(Some(threads))
            .integrate(
                &problems,
                || Ok(blow_up_system()),
                |n| {
                    Rk45::new(
                        n,
                        Rk45Options::with_tol(Tolerances {
                            rtol: 1e-10,
                            atol: 1e-12.into(),
                        }),
                    )
                },
                |_| Integrator::new().output(Output::Final),
            )
            .unwrap();
        let status: Vec<Status> = outcomes.iter().map(Outcome::status).collect();
        let (ok, failed, panicked) = (Status::Ok, Status::Failed, Status::Panicked);
        assert_eq!(
            status,
            [ok, failed, ok, panicked, ok, ok],
            "{threads} threads"
        );
        // Exact solution y0 / (1 − y0 t) at t = 1, to the tolerances.
        for (k, &y0) in y0s.iter().enumerate() {
            if let Some(s) = outcomes[k].value() {
                let exact = y0 / (1.0 - y0);
                assert!((s.y_final[0] - exact).abs() <= 1e-8 * exact.max(1.0), "{k}");
            }
        }
        match &outcomes[3].result {
            Err(RunError::Panicked { message }) => assert_eq!(message, "negative state -1"),
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            outcomes[1].result,
            Err(RunError::Failed(kane::Error::Ode(_)))
        ));
    }
}

#[test]
fn a_bad_parameter_fails_its_case_naming_the_parameter() {
    let mut cases = spread_of_cases(5);
    cases[1].params.yellow_arm_mass = Some(-2.0);
    cases[3].params.length = f64::NAN;
    let opts = options(
        Method::Rk45 {
            rtol: 1e-8,
            atol: 1e-10,
        },
        5.0,
    );
    for threads in THREADS {
        let outcomes = run_cases(&Batch::new().threads(Some(threads)), &cases, &opts).unwrap();
        let status: Vec<Status> = outcomes.iter().map(Outcome::status).collect();
        assert_eq!(
            status,
            [
                Status::Ok,
                Status::Failed,
                Status::Ok,
                Status::Failed,
                Status::Ok
            ]
        );
        match &outcomes[1].result {
            Err(RunError::Failed(kane::Error::Build(kane::BuildError::InvalidParameter {
                name,
                value,
                ..
            }))) => assert_eq!((*name, *value), ("yellow_arm_mass", -2.0)),
            other => panic!("{other:?}"),
        }
        assert!(outcomes[3].error_message().unwrap().contains("length"));
    }
    // A diverging integration: RK4 with a 40 s step on the tumbling robot.
    let diverging = options(Method::Rk4 { dt: 40.0 }, 300.0);
    let outcomes = run_cases(&Batch::new().threads(Some(2)), &cases[..1], &diverging).unwrap();
    let serial = cases[0].run(&diverging).unwrap_err();
    match &outcomes[0].result {
        Err(RunError::Failed(e)) => assert_eq!(e, &serial),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_panic_rebuilds_the_workers_state_and_a_failed_build_is_retried() {
    let builds = AtomicUsize::new(0);
    // One thread: cases run in order on one worker.
    let cases = [1, 2, -3, 4, 0, 5];
    let outcomes = Batch::new()
        .threads(Some(1))
        .run(
            &cases,
            || {
                let n = builds.fetch_add(1, Ordering::Relaxed);
                // The second build fails; the third succeeds.
                if n == 1 {
                    Err(kane::EvalError::InvalidParameter {
                        context: "test worker".into(),
                        name: "build",
                        value: n as f64,
                        reason: "fails once",
                    }
                    .into())
                } else {
                    Ok(Vec::<i32>::new())
                }
            },
            |seen: &mut Vec<i32>, &case: &i32| {
                assert!(case >= 0, "negative case");
                seen.push(case);
                Ok(seen.len())
            },
        )
        .unwrap();
    // Build 0 serves cases 1, 2 and panics on −3; build 1 fails for case
    // 4; build 2 serves 0 and 5.
    assert_eq!(builds.load(Ordering::Relaxed), 3);
    assert_eq!(outcomes[0].result, Ok(1));
    assert_eq!(outcomes[1].result, Ok(2));
    assert_eq!(outcomes[2].status(), Status::Panicked);
    assert!(matches!(
        &outcomes[3].result,
        Err(RunError::Failed(e)) if e.to_string().contains("fails once")
    ));
    assert_eq!(outcomes[4].result, Ok(1));
    assert_eq!(outcomes[5].result, Ok(2));
}
