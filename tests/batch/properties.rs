//! Properties of batches over random inputs.

use super::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random lists of cheap problems (some diverging, some panicking), at a
    /// random thread count: the batch is the serial run, case by case, bit
    /// for bit, and the progress callback counts each case once.
    #[test]
    fn batch_equals_serial_on_random_case_lists(
        y0s in prop::collection::vec(-0.2..1.5f64, 0..40),
        threads in 1..=4usize,
    ) {
        let problems: Vec<InitialValue> = y0s
            .iter()
            .map(|&y0| InitialValue { t0: 0.0, y0: vec![y0], t_end: 1.0 })
            .collect();
        let stepper = |n| Rk45::new(n, Rk45Options::default());
        let integrator = |_: &InitialValue| Integrator::new().output(Output::Interval(0.125));
        let count = AtomicUsize::new(0);
        let outcomes = Batch::new()
            .threads(Some(threads))
            .progress(|done, total| {
                assert_eq!(total, problems.len());
                count.fetch_add(done, Ordering::Relaxed);
            })
            .integrate(&problems, || Ok(blow_up_system()), stepper, integrator)
            .unwrap();
        let n = problems.len();
        // Σ completed over the calls is 1 + 2 + ... + n exactly when each
        // value 1..=n came once (they arrive in order: see the test above).
        prop_assert_eq!(count.load(Ordering::Relaxed), n * (n + 1) / 2);
        prop_assert_eq!(outcomes.len(), n);
        for (p, outcome) in problems.iter().zip(&outcomes) {
            let alone = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                let mut sys = blow_up_system();
                integrator(p).run(&mut sys, &mut stepper(1).unwrap(), p.t0, &p.y0, p.t_end)
            }));
            match (alone, &outcome.result) {
                (Ok(Ok(want)), Ok(got)) => prop_assert_eq!(solution_bits(got), solution_bits(&want)),
                (Ok(Err(want)), Err(RunError::Failed(got))) => prop_assert_eq!(got, &kane::Error::from(want)),
                (Err(_), Err(RunError::Panicked { .. })) => {}
                (alone, got) => prop_assert!(false, "y0 {:?}: alone {:?}, batch {:?}", p.y0, alone.map(|r| r.map(|s| s.y_final)), got),
            }
        }
    }

    /// Random space robot cases (arm masses, lengths, motions, rates; some
    /// invalid) over a short span, at a random thread count.
    #[test]
    fn space_robot_batch_equals_serial_on_random_cases(
        draws in prop::collection::vec(
            (0.5..3.0f64, -0.5..2.0f64, -1.0..1.0f64, 0.1..2.0f64, -0.6..0.6f64),
            1..6,
        ),
        threads in 1..=4usize,
    ) {
        let cases: Vec<SpaceRobotCase> = draws
            .iter()
            .map(|&(yellow_mass, green_length, amplitude, rate, spin)| {
                let mut c = SpaceRobotCase::seed();
                c.params.yellow_arm_mass = Some(yellow_mass);
                c.params.green_arm_length = Some(green_length); // invalid below 0
                c.params.green_amplitude = amplitude;
                c.params.yellow_frequency = rate;
                c.scenario.initial_angular_velocity.x = spin;
                c
            })
            .collect();
        let opts = options(Method::Rk45 { rtol: 1e-8, atol: 1e-10 }, 3.0);
        let outcomes = run_cases(&Batch::new().threads(Some(threads)), &cases, &opts).unwrap();
        for (case, outcome) in cases.iter().zip(&outcomes) {
            match (case.run(&opts), &outcome.result) {
                (Ok(want), Ok(got)) => prop_assert_eq!(summary_bits(got), summary_bits(&want)),
                (Err(want), Err(RunError::Failed(got))) => {
                    prop_assert!(case.params.green_arm_length.unwrap() <= 0.0);
                    prop_assert_eq!(got, &want);
                }
                (want, got) => prop_assert!(false, "{:?} vs {:?}", want, got),
            }
        }
    }
}

#[test]
fn panic_messages_statuses_and_wall_times_are_reported() {
    let cases = [0u8, 1, 2, 3];
    let outcomes = Batch::new()
        .threads(Some(2))
        .run(
            &cases,
            || Ok(()),
            |_, &k| match k {
                0 => panic!("a literal message"),
                1 => panic!("formatted {}", k),
                2 => std::panic::panic_any(42i32),
                _ => {
                    std::thread::sleep(std::time::Duration::from_millis(20));
                    Ok(k)
                }
            },
        )
        .unwrap();
    let message = |k: usize| match &outcomes[k].result {
        Err(RunError::Panicked { message }) => message.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(message(0), "a literal message");
    assert_eq!(message(1), "formatted 1");
    assert_eq!(message(2), "panic with a payload that is not a string");
    assert_eq!(
        outcomes[0].error_message().unwrap(),
        "the run panicked: a literal message"
    );
    assert_eq!(outcomes[0].status().to_string(), "panicked");
    assert_eq!(Status::Failed.as_str(), "failed");
    assert_eq!(Status::Ok.as_str(), "ok");
    assert_eq!(outcomes[3].value(), Some(&3));
    assert_eq!(outcomes[3].error_message(), None);
    assert_eq!(outcomes[0].value(), None);
    // The wall time covers the run (a 20 ms sleep), and is given in seconds.
    assert!(outcomes[3].wall_time >= std::time::Duration::from_millis(20));
    assert_eq!(
        outcomes[3].wall_time_s(),
        outcomes[3].wall_time.as_secs_f64()
    );
    assert!(outcomes[3].wall_time_s() < 10.0);
    let batch = Batch::new().threads(Some(3)).progress(|_, _| {});
    assert_eq!(
        format!("{batch:?}"),
        "Batch { threads: Some(3), progress: true }"
    );
    assert_eq!(
        format!("{:?}", Batch::default()),
        "Batch { threads: None, progress: false }"
    );
}
