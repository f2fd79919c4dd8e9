//! `kane::batch`: batch results equal the cases run one by one, bit for bit,
//! at 1, 2 and 4 threads; failures (a bad parameter, a diverging
//! integration, a panicking closure) stay with their case; the progress
//! callback counts every case once; the space robot's case summary agrees
//! with `SpaceRobot::simulate`.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use kane::MultibodySystem;
use kane::batch::{Batch, BatchError, InitialValue, Outcome, RunError, Status};
use kane::models::space_robot::{
    CaseSummary, Method, Sample, Scenario, SimulationOptions, SpaceRobot, SpaceRobotCase,
    SpaceRobotParams, run_cases,
};
use kane::ode::{
    Dop853, Dop853Options, FnSystem, Integrator, Ode45, Ode45Options, OdeError, Output, PostStep,
    Radau5, Radau5Options, Rk4, Rk4Step, Rk45, Rk45Options, Solution, Stepper, Tolerances,
};
use nalgebra::Vector3;
use proptest::prelude::*;

const THREADS: [usize; 3] = [1, 2, 4];

/// Every `f64` of a sample, as bits.
fn sample_bits(s: &Sample, out: &mut Vec<u64>) {
    let q = s.orientation.quaternion();
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let values = [
        &[s.t][..],
        &v3(&s.position),
        &[q.w, q.i, q.j, q.k],
        &[s.euler_123.0, s.euler_123.1, s.euler_123.2],
        &v3(&s.velocity),
        &v3(&s.angular_velocity),
        &[s.theta_y, s.theta_z],
        &v3(&s.linear_momentum),
        &v3(&s.angular_momentum),
        &[s.kinetic_energy],
        &v3(&s.system_center_of_mass),
    ];
    out.extend(values.iter().flat_map(|v| v.iter()).map(|x| x.to_bits()));
}

/// Every output value of a summary, as bits (the counters as themselves).
fn summary_bits(s: &CaseSummary) -> Vec<u64> {
    let mut out = Vec::new();
    sample_bits(&s.final_state, &mut out);
    out.extend(
        [
            s.attitude_change,
            s.angular_momentum_drift,
            s.linear_momentum_drift,
            s.max_yellow_drive_torque,
            s.max_green_drive_torque,
        ]
        .map(f64::to_bits),
    );
    let st = &s.stats;
    out.extend(
        [
            s.samples,
            st.accepted_steps,
            st.rejected_steps,
            st.rhs_evaluations,
            st.jacobian_evaluations,
            st.lu_decompositions,
        ]
        .map(|n| n as u64),
    );
    out
}

/// Every output value of a solution, as bits.
fn solution_bits(s: &Solution) -> Vec<u64> {
    let mut out: Vec<u64> = s.t.iter().chain(&s.y).map(|x| x.to_bits()).collect();
    out.push(s.t_final.to_bits());
    out.extend(s.y_final.iter().map(|x| x.to_bits()));
    for e in &s.events {
        out.push(e.index as u64);
        out.push(e.t.to_bits());
        out.extend(e.y.iter().map(|x| x.to_bits()));
    }
    let st = &s.stats;
    out.extend(
        [
            st.accepted_steps,
            st.rejected_steps,
            st.rhs_evaluations,
            st.jacobian_evaluations,
            st.lu_decompositions,
        ]
        .map(|n| n as u64),
    );
    out
}

/// A deterministic spread of space robot cases around the seed: arm masses,
/// lengths, joint amplitudes and rates, initial attitude and body rates.
fn spread_of_cases(n: usize) -> Vec<SpaceRobotCase> {
    (0..n)
        .map(|k| {
            let x = k as f64 / n as f64;
            let mut case = SpaceRobotCase::seed();
            case.params.satellite_mass = 4.0 + 2.0 * x;
            case.params.yellow_arm_mass = (k % 2 == 1).then_some(1.0 + x);
            case.params.green_arm_length = (k % 3 == 2).then_some(0.8 + 0.4 * x);
            case.params.yellow_amplitude = (20.0 + 10.0 * x).to_radians();
            case.params.green_frequency = 0.8 + 0.5 * x;
            case.scenario.initial_orientation =
                kane::attitude::quaternion_from_euler_123(0.785, -1.466 + 0.3 * x, 0.105);
            case.scenario.initial_angular_velocity = Vector3::new(0.45 - 0.2 * x, 0.03, -0.02);
            case
        })
        .collect()
}

fn options(method: Method, t_end: f64) -> SimulationOptions {
    SimulationOptions {
        method,
        t_end,
        output_dt: 0.5,
    }
}

fn assert_cases_match_serial(cases: &[SpaceRobotCase], opts: &SimulationOptions) {
    let serial: Vec<_> = cases.iter().map(|c| c.run(opts)).collect();
    for threads in THREADS {
        let outcomes = run_cases(&Batch::new().threads(Some(threads)), cases, opts).unwrap();
        assert_eq!(outcomes.len(), cases.len());
        for (k, (outcome, expected)) in outcomes.iter().zip(&serial).enumerate() {
            match (&outcome.result, expected) {
                (Ok(got), Ok(want)) => assert_eq!(
                    summary_bits(got),
                    summary_bits(want),
                    "case {k} at {threads} threads"
                ),
                (Err(RunError::Failed(got)), Err(want)) => assert_eq!(got, want, "case {k}"),
                (got, want) => panic!("case {k} at {threads} threads: {got:?} vs {want:?}"),
            }
        }
    }
}

#[test]
fn space_robot_batch_equals_serial_runs_bit_for_bit_at_1_2_4_threads() {
    // The seed's 300 s at the seed tolerances: the full run, 3,639 steps each.
    let cases = spread_of_cases(8);
    let seed_options = SimulationOptions::default();
    assert_cases_match_serial(&cases, &seed_options);
}

#[test]
fn space_robot_batch_equals_serial_runs_with_every_method() {
    let cases = spread_of_cases(6);
    for method in [
        Method::Dop853 {
            rtol: 1e-10,
            atol: 1e-12,
        },
        Method::Radau {
            rtol: 1e-6,
            atol: 1e-9,
        },
        Method::Rk4 { dt: 0.01 },
    ] {
        assert_cases_match_serial(&cases, &options(method, 20.0));
    }
}

/// N initial states of one multibody model, integrated one by one with a
/// fresh system and stepper each.
fn serial_solutions<M: Stepper>(
    robot: &SpaceRobot,
    problems: &[InitialValue],
    stepper: impl Fn(usize) -> Result<M, OdeError>,
    integrator: impl Fn(&InitialValue) -> Integrator<'static>,
) -> Vec<Result<Solution, kane::Error>> {
    problems
        .iter()
        .map(|p| {
            let mut system = MultibodySystem::new(robot.model());
            let mut stepper = stepper(p.y0.len())?;
            Ok(integrator(p).run(&mut system, &mut stepper, p.t0, &p.y0, p.t_end)?)
        })
        .collect()
}

fn assert_integrate_matches_serial<M: Stepper>(
    robot: &SpaceRobot,
    problems: &[InitialValue],
    stepper: impl Fn(usize) -> Result<M, OdeError> + Sync,
    integrator: impl Fn(&InitialValue) -> Integrator<'static> + Sync,
) {
    let serial = serial_solutions(robot, problems, &stepper, &integrator);
    for threads in THREADS {
        let outcomes = Batch::new()
            .threads(Some(threads))
            .integrate(
                problems,
                || Ok(MultibodySystem::new(robot.model())),
                &stepper,
                &integrator,
            )
            .unwrap();
        for (k, (outcome, expected)) in outcomes.iter().zip(&serial).enumerate() {
            let got = outcome.result.as_ref().unwrap();
            let want = expected.as_ref().unwrap();
            assert_eq!(
                solution_bits(got),
                solution_bits(want),
                "problem {k} at {threads} threads"
            );
        }
    }
}

fn seed_problems(n: usize, t_end: f64) -> Vec<InitialValue> {
    (0..n)
        .map(|k| {
            let mut y0 = Scenario::seed().initial_state();
            y0[7] += 0.1 * k as f64; // u1
            y0[10] -= 0.03 * k as f64; // u4
            y0[12] += 0.02 * k as f64; // u6
            InitialValue {
                t0: 0.0,
                y0,
                t_end: t_end + k as f64,
            }
        })
        .collect()
}

#[test]
fn integrate_equals_serial_runs_with_every_stepper_and_output_rule() {
    // The workers reuse one system (and its workspace) across their runs:
    // this compares against a fresh system per problem.
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let problems = seed_problems(6, 8.0);
    let tol = Tolerances {
        rtol: 1e-9,
        atol: 1e-11.into(),
    };
    let interval = |_: &InitialValue| Integrator::new().output(Output::Interval(0.25));
    let steps = |_: &InitialValue| Integrator::new();
    let times =
        |p: &InitialValue| Integrator::new().output(Output::Times(vec![p.t0, 1.0, 2.5, p.t_end]));
    let rk45 = |n| Rk45::new(n, Rk45Options::with_tol(tol.clone()));
    assert_integrate_matches_serial(&robot, &problems, rk45, interval);
    assert_integrate_matches_serial(&robot, &problems, rk45, steps);
    assert_integrate_matches_serial(&robot, &problems, rk45, times);
    assert_integrate_matches_serial(
        &robot,
        &problems,
        |n| Dop853::new(n, Dop853Options::scipy(tol.clone())),
        interval,
    );
    assert_integrate_matches_serial(
        &robot,
        &problems,
        |n| {
            Ode45::new(
                n,
                Ode45Options {
                    tol: tol.clone(),
                    ..Ode45Options::default()
                },
            )
        },
        |_: &InitialValue| Integrator::new().output(Output::Refine(4)),
    );
    assert_integrate_matches_serial(
        &robot,
        &problems,
        |n| {
            Radau5::new(
                n,
                Radau5Options::with_tol(Tolerances {
                    rtol: 1e-6,
                    atol: 1e-9.into(),
                }),
            )
        },
        steps,
    );
    assert_integrate_matches_serial(
        &robot,
        &problems,
        |n| Rk4::new(n, Rk4Step::Size(0.01)),
        steps,
    );
}

#[test]
fn integrate_with_a_post_step_hook_and_events_equals_serial_runs() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model: &'static kane::Model = Box::leak(Box::new(robot.model().clone()));
    let nq = model.nq();
    let problems = seed_problems(5, 6.0);
    let integrator = move |_: &InitialValue| {
        Integrator::new()
            .output(Output::Interval(0.5))
            .post_step(move |_, y: &mut [f64]| {
                model.normalize_quaternions(&mut y[..nq])?;
                Ok(PostStep::Projected)
            })
            // The quaternion's x component crossing 0.2.
            .event(kane::ode::Event::new(|_, y: &[f64]| y[4] - 0.2))
    };
    assert_integrate_matches_serial(
        &robot,
        &problems,
        |n| Rk45::new(n, Rk45Options::default()),
        integrator,
    );
}

/// y' = y², y(0) = y0: blows up at t = 1/y0. The closure panics for a
/// negative y0, as a user's closure might.
fn blow_up_system() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t, y: &[f64], dydt: &mut [f64]| {
        assert!(y[0] >= 0.0, "negative state {}", y[0]);
        dydt[0] = y[0] * y[0];
    })
}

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

fn progress_calls(threads: usize, n: usize) -> (Vec<(usize, usize)>, Vec<Status>) {
    let calls = Mutex::new(Vec::new());
    let cases: Vec<i64> = (0..n as i64).collect();
    let outcomes = Batch::new()
        .threads(Some(threads))
        .progress(|done, total| calls.lock().unwrap().push((done, total)))
        .run(
            &cases,
            || Ok(()),
            |_, &k| {
                assert!(k % 7 != 3, "panics on k = 3 mod 7");
                if k % 5 == 4 {
                    return Err(kane::EvalError::InvalidParameter {
                        context: "test".into(),
                        name: "k",
                        value: k as f64,
                        reason: "fails on 4 mod 5",
                    }
                    .into());
                }
                Ok(k)
            },
        )
        .unwrap();
    (
        calls.into_inner().unwrap(),
        outcomes.iter().map(Outcome::status).collect(),
    )
}

#[test]
fn progress_counts_to_n_once_per_case_in_order() {
    for threads in THREADS {
        for n in [0, 1, 2, 3, 50] {
            let (calls, status) = progress_calls(threads, n);
            let expected: Vec<(usize, usize)> = (1..=n).map(|k| (k, n)).collect();
            assert_eq!(calls, expected, "{threads} threads, {n} cases");
            assert_eq!(status.len(), n);
            if n == 50 {
                assert!(status.contains(&Status::Panicked) && status.contains(&Status::Failed));
            }
        }
    }
}

#[test]
fn a_panicking_progress_callback_is_dropped_and_the_runs_go_on() {
    let calls = AtomicUsize::new(0);
    let cases: Vec<u32> = (0..20).collect();
    let outcomes = Batch::new()
        .threads(Some(2))
        .progress(|done, _| {
            calls.fetch_add(1, Ordering::Relaxed);
            assert!(done < 5, "progress bar broke");
        })
        .run(&cases, || Ok(()), |_, &k| Ok(2 * k))
        .unwrap();
    // Calls 1..=4 return, call 5 panics, and then none is made.
    assert_eq!(calls.load(Ordering::Relaxed), 5);
    let values: Vec<u32> = outcomes.iter().map(|o| *o.value().unwrap()).collect();
    assert_eq!(values, (0..20).map(|k| 2 * k).collect::<Vec<_>>());
}

#[test]
fn zero_threads_is_refused_and_an_empty_batch_is_empty() {
    let cases = [1.0];
    let err = Batch::new()
        .threads(Some(0))
        .run(&cases, || Ok(()), |_, &x: &f64| Ok(x))
        .unwrap_err();
    assert_eq!(err, BatchError::ZeroThreads);
    assert!(err.to_string().contains("at least 1"));
    let empty: [f64; 0] = [];
    let outcomes = Batch::new()
        .threads(Some(4))
        .run(&empty, || Ok(()), |_, &x: &f64| Ok(x))
        .unwrap();
    assert!(outcomes.is_empty());
    // None: rayon's default count.
    let outcomes = Batch::new()
        .run(&[1.0, 2.0, 3.0], || Ok(()), |_, &x: &f64| Ok(x * x))
        .unwrap();
    let values: Vec<f64> = outcomes.iter().map(|o| *o.value().unwrap()).collect();
    assert_eq!(values, [1.0, 4.0, 9.0]);
}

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
