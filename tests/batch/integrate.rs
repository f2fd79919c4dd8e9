//! Generic batches of initial-value problems against serial runs.

use super::*;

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
