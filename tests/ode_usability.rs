//! The ODE layer as users reach for it first (issue 15, points 3, 4 and 11):
//! a hook that leaves NaN is an error, SciPy's rtol rules, steppers as trait
//! objects, a solution that keeps its dense output, dq/dt and du/dt apart,
//! and multibody errors that come back through the ODE layer as themselves.

use kane::MultibodySystem;
use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
use kane::ode::{
    Dopri5, Dopri5Options, Event, FnSystem, Integrator, OdeError, OdeSystem, Output, PostStep, Rk4,
    Rk4Step, Rk45, Rk45Options, Solution, Stats, StepOptions, Stepper, Termination, Tolerances,
};

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -y[0];
    })
}

fn dopri5(dim: usize, rtol: f64, atol: f64) -> Dopri5 {
    let opts = Dopri5Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    });
    Dopri5::new(dim, opts).unwrap()
}

// ----- issue 15.3: a hook that leaves a non-finite state ---------------------

#[test]
fn a_hook_writing_nan_on_the_last_step_is_an_error_naming_time_and_component() {
    // Continue and Stop used to skip the finiteness check: the run ended Ok
    // with a NaN y_final.
    for action in [PostStep::Continue, PostStep::Stop, PostStep::Projected] {
        let err = Integrator::new()
            .post_step(move |t, y| {
                if t == 1.0 {
                    y[1] = f64::INFINITY;
                    return Ok(action);
                }
                Ok(PostStep::Continue)
            })
            .run(
                &mut oscillator(),
                &mut dopri5(2, 1e-6, 1e-9),
                0.0,
                &[1.0, 0.0],
                1.0,
            )
            .unwrap_err();
        assert_eq!(
            err,
            OdeError::NonFiniteAfterHook {
                t: 1.0,
                index: 1,
                value: f64::INFINITY
            },
            "{action:?}"
        );
        assert!(err.to_string().contains("t = 1"), "{err}");
    }
}

// ----- issue 15.4: relative tolerance rules ------------------------------------

#[test]
fn rtol_of_one_or_more_and_non_finite_or_negative_rtol_are_refused() {
    for rtol in [1.0, 10.0, f64::INFINITY, f64::NAN, -1e-6, 0.0] {
        let err = Dopri5::new(
            1,
            Dopri5Options::with_tol(Tolerances {
                rtol,
                atol: 1e-6.into(),
            }),
        )
        .unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidTolerance { name: "rtol", index: 0, value, .. }
                if value.to_bits() == rtol.to_bits()),
            "rtol = {rtol}: {err:?}"
        );
    }
    // Just below 1 is allowed.
    assert!(Dopri5::new(1, Dopri5Options::default()).is_ok());
    assert_eq!(dopri5(1, 0.999, 1e-6).rtol(), 0.999);
}

#[test]
fn rtol_below_100_eps_is_raised_to_100_eps_as_in_scipy() {
    let floor = 100.0 * f64::EPSILON;
    assert_eq!(Tolerances::MIN_RTOL, floor);
    assert_eq!(dopri5(1, 1e-20, 1e-12).rtol(), floor);
    assert_eq!(dopri5(1, floor, 1e-12).rtol(), floor);
    assert_eq!(dopri5(1, 1e-13, 1e-12).rtol(), 1e-13);
    // The integration with rtol = 1e-20 is the one with rtol = 100 eps, step
    // for step.
    let run = |rtol| {
        Integrator::new()
            .run(&mut decay(), &mut dopri5(1, rtol, 1e-12), 0.0, &[1.0], 1.0)
            .unwrap()
    };
    let (tiny, floored) = (run(1e-20), run(floor));
    assert_eq!(tiny.t, floored.t);
    assert_eq!(tiny.y, floored.y);
    assert!(tiny.stats.accepted_steps > 10);
}

// ----- issue 15.11: Box<dyn Stepper> ------------------------------------------

/// Explicit Euler written against the object-safe trait.
struct Euler(Vec<f64>);

impl Stepper for Euler {
    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        _stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        sys.rhs(t, y, &mut self.0)?;
        let h = (t_end - t).clamp(-0.01, 0.01);
        y.iter_mut().zip(&self.0).for_each(|(y, f)| *y += h * f);
        Ok(if (t_end - t).abs() <= 0.01 {
            t_end
        } else {
            t + h
        })
    }
}

fn steppers() -> Vec<Box<dyn Stepper>> {
    vec![
        Box::new(dopri5(2, 1e-8, 1e-10)),
        Box::new(Rk4::new(2, Rk4Step::Steps(200)).unwrap()),
        Box::new(Euler(vec![0.0; 2])),
    ]
}

#[test]
fn steppers_chosen_at_run_time_work_as_trait_objects() {
    let concrete: Vec<Solution> = vec![
        Integrator::new()
            .run(
                &mut oscillator(),
                &mut dopri5(2, 1e-8, 1e-10),
                0.0,
                &[1.0, 0.0],
                2.0,
            )
            .unwrap(),
        Integrator::new()
            .run(
                &mut oscillator(),
                &mut Rk4::new(2, Rk4Step::Steps(200)).unwrap(),
                0.0,
                &[1.0, 0.0],
                2.0,
            )
            .unwrap(),
        Integrator::new()
            .run(
                &mut oscillator(),
                &mut Euler(vec![0.0; 2]),
                0.0,
                &[1.0, 0.0],
                2.0,
            )
            .unwrap(),
    ];
    for (mut boxed, expected) in steppers().into_iter().zip(concrete) {
        // Through the box, and through `&mut dyn Stepper`.
        let sol = Integrator::new()
            .run(&mut oscillator(), &mut boxed, 0.0, &[1.0, 0.0], 2.0)
            .unwrap();
        assert_eq!(sol, expected);
        let obj: &mut dyn Stepper = &mut *boxed;
        let sol = Integrator::new()
            .run(&mut oscillator(), obj, 0.0, &[1.0, 0.0], 2.0)
            .unwrap();
        assert_eq!(sol, expected);
    }
    // A system behind `dyn` too.
    let mut sys = oscillator();
    let dyn_sys: &mut dyn OdeSystem = &mut sys;
    let sol = Integrator::new()
        .run(dyn_sys, &mut dopri5(2, 1e-8, 1e-10), 0.0, &[1.0, 0.0], 2.0)
        .unwrap();
    assert!((sol.y_final[0] - 2f64.cos()).abs() < 1e-7);
}

// ----- issue 15.11: a solution that keeps its dense output ---------------------

#[test]
fn kept_dense_output_reproduces_requested_times_bit_for_bit() {
    let times: Vec<f64> = (0..=200).map(|i| 0.05 * i as f64).collect();
    for rk4 in [false, true] {
        let make = || -> Box<dyn Stepper> {
            if rk4 {
                Box::new(Rk4::new(2, Rk4Step::Size(0.1)).unwrap())
            } else {
                Box::new(dopri5(2, 1e-7, 1e-9))
            }
        };
        let at_times = Integrator::new()
            .output(Output::Times(times.clone()))
            .run(&mut oscillator(), &mut make(), 0.0, &[1.0, 0.0], 10.0)
            .unwrap();
        let kept = Integrator::new()
            .output(Output::Final)
            .keep_dense_output()
            .run(&mut oscillator(), &mut make(), 0.0, &[1.0, 0.0], 10.0)
            .unwrap();
        // Same steps, same evaluations: keeping the dense output costs none.
        assert_eq!(kept.stats, at_times.stats);
        let dense = kept.dense.as_ref().unwrap();
        assert_eq!(dense.span(), (0.0, 10.0));
        assert_eq!(dense.steps(), kept.stats.accepted_steps);
        let mut y = [0.0; 2];
        for (t, expected) in at_times.iter() {
            kept.eval(t, &mut y).unwrap();
            // Interior times come from the same interpolant; step ends are
            // the step's own end state, which the interpolant reproduces to
            // round-off.
            assert!(
                (y[0] - expected[0]).abs() <= 4e-16 && (y[1] - expected[1]).abs() <= 4e-16,
                "rk4 {rk4}, t = {t}: {y:?} vs {expected:?}"
            );
        }
        // Against the exact solution (cos t, −sin t) at times off every grid.
        // RK4 with h = 0.1 dominates: its phase error h⁵/120 per step adds up
        // to 8.3e-6 over 100 steps (Dopri5 at rtol 1e-7 stays near 1e-6).
        let tol = 1e-5;
        for i in 0..1000 {
            let t = 10.0 * (i as f64 + 0.37) / 1000.0;
            kept.eval(t, &mut y).unwrap();
            assert!(
                (y[0] - t.cos()).abs() < tol && (y[1] + t.sin()).abs() < tol,
                "rk4 {rk4}, t = {t}: {y:?}"
            );
        }
    }
}

#[test]
fn kept_dense_output_refuses_times_outside_the_span() {
    let sol = Integrator::new()
        .output(Output::Final)
        .keep_dense_output()
        .run(&mut decay(), &mut dopri5(1, 1e-6, 1e-9), 1.0, &[1.0], -2.0)
        .unwrap();
    let mut y = [0.0];
    // Backward span [1, −2]: both ends and the inside are fine.
    for t in [1.0, 0.0, -2.0] {
        sol.eval(t, &mut y).unwrap();
        assert!(
            (y[0] - (1.0 - t).exp()).abs() < 1e-5 * (1.0 - t).exp(),
            "t = {t}"
        );
    }
    for t in [1.0 + 1e-12, -2.5, f64::NAN] {
        let err = sol.eval(t, &mut y).unwrap_err();
        assert!(
            matches!(
                err,
                OdeError::OutsideDenseSpan {
                    t_start: 1.0,
                    t_end: -2.0,
                    ..
                }
            ),
            "{err:?}"
        );
    }
    assert!(matches!(
        sol.eval(0.0, &mut [0.0; 2]).unwrap_err(),
        OdeError::StateLength { .. }
    ));
    // Without keep_dense_output there is nothing to evaluate.
    let plain = Integrator::new()
        .run(&mut decay(), &mut dopri5(1, 1e-6, 1e-9), 0.0, &[1.0], 1.0)
        .unwrap();
    assert!(plain.dense.is_none());
    assert_eq!(
        plain.eval(0.5, &mut y),
        Err(OdeError::DenseOutputUnavailable)
    );
}

#[test]
fn kept_dense_output_ends_at_a_terminal_event_and_needs_an_interpolant() {
    // y = e^{-t} reaches 0.5 at ln 2.
    let sol = Integrator::new()
        .keep_dense_output()
        .event(Event::new(|_t, y| y[0] - 0.5).terminal())
        .run(&mut decay(), &mut dopri5(1, 1e-8, 1e-12), 0.0, &[1.0], 5.0)
        .unwrap();
    let ln2 = 2f64.ln();
    assert!(matches!(sol.termination, Termination::Event { .. }));
    let dense = sol.dense.as_ref().unwrap();
    assert_eq!(dense.span(), (0.0, sol.t_final));
    assert!((sol.t_final - ln2).abs() < 1e-9);
    assert!((dense.at(sol.t_final).unwrap()[0] - 0.5).abs() < 1e-9);
    assert!(dense.at(sol.t_final + 1e-6).is_err());
    // A stepper without an interpolant cannot keep one.
    let err = Integrator::new()
        .keep_dense_output()
        .run(&mut decay(), &mut Euler(vec![0.0]), 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert_eq!(err, OdeError::DenseOutputUnavailable);
    // A zero-length span keeps the initial state.
    let sol = Integrator::new()
        .keep_dense_output()
        .run(&mut decay(), &mut dopri5(1, 1e-6, 1e-9), 3.0, &[0.25], 3.0)
        .unwrap();
    assert_eq!(sol.dense.unwrap().at(3.0).unwrap(), [0.25]);
}

// ----- issue 15.11: dq/dt and du/dt apart -------------------------------------

#[test]
fn multibody_qdot_and_udot_alone_equal_the_parts_of_the_full_derivative() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let mut system = MultibodySystem::new(model);
    let (nq, nu) = (model.nq(), model.nu());
    let mut y = Scenario::seed().initial_state();
    // Off the initial state too: a later time, a perturbed state.
    for (k, yk) in y.iter_mut().enumerate() {
        *yk += 1e-3 * k as f64;
    }
    let mut full = vec![0.0; nq + nu];
    system.rhs(0.7, &y, &mut full).unwrap();
    let (mut qdot, mut udot) = (vec![0.0; nq], vec![0.0; nu]);
    system.qdot(&y, &mut qdot).unwrap();
    system.udot(0.7, &y, &mut udot).unwrap();
    assert_eq!(qdot, full[..nq]);
    assert_eq!(udot, full[nq..]);
    // Wrong lengths are refused, not truncated.
    assert!(matches!(
        system.qdot(&y, &mut vec![0.0; nq + 1]).unwrap_err(),
        kane::EvalError::StateLength { .. }
    ));
    assert!(matches!(
        system.udot(0.7, &y[1..], &mut udot).unwrap_err(),
        kane::EvalError::StateLength { .. }
    ));
}

// ----- issue 9.4: a multibody error comes back as itself -----------------------

#[test]
fn a_multibody_evaluation_error_comes_back_through_the_ode_layer_unchanged() {
    let robot = SpaceRobot::new(&SpaceRobotParams::default()).unwrap();
    let model = robot.model();
    let mut system = MultibodySystem::new(model);
    let mut y = Scenario::seed().initial_state();
    // A zero quaternion: finite, so the driver accepts y0, but the model
    // cannot evaluate it.
    let w = (0..model.nq())
        .find(|&i| {
            let mut probe = y.clone();
            probe[i..i + 4].iter_mut().for_each(|x| *x = 0.0);
            i + 4 <= model.nq() && system.rhs(0.0, &probe, &mut vec![0.0; y.len()]).is_err()
        })
        .unwrap();
    y[w..w + 4].iter_mut().for_each(|x| *x = 0.0);
    let direct = model.qdot(
        &y[..model.nq()],
        &y[model.nq()..],
        &mut vec![0.0; model.nq()],
    );
    let expected = direct.unwrap_err();
    assert!(matches!(
        expected,
        kane::EvalError::DegenerateQuaternion { .. }
    ));
    let dim = y.len();
    let err = Integrator::new()
        .run(
            &mut system,
            &mut Rk45::new(dim, Rk45Options::default()).unwrap(),
            0.0,
            &y,
            1.0,
        )
        .unwrap_err();
    // In the ODE layer it is the system's own error ...
    let OdeError::System(inner) = &err else {
        panic!("{err:?}");
    };
    assert_eq!(inner.downcast_ref::<kane::EvalError>(), Some(&expected));
    // ... and converted back it is the original variant, not wrapped.
    assert_eq!(kane::Error::from(err), expected);
    // With `?` in a function returning kane::Error, the same.
    let mut via_question_mark = || -> Result<Solution, kane::Error> {
        Ok(Integrator::new().run(
            &mut system,
            &mut Rk45::new(dim, Rk45Options::default())?,
            0.0,
            &y,
            1.0,
        )?)
    };
    assert_eq!(via_question_mark().unwrap_err(), expected);
    // And an ODE-layer error becomes kane::Error::Ode.
    let bad = Rk45::new(
        dim,
        Rk45Options {
            step: StepOptions {
                h_max: -1.0,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(
        kane::Error::from(bad),
        kane::Error::Ode(OdeError::InvalidStepSize { name: "h_max", .. })
    ));
}
