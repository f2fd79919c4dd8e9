//! Every bad input and failure mode gives a typed error (no panic, no endless
//! loop).

use kane::Error;
use kane::ode::{
    AbsTol, Event, FnSystem, Integrator, OdeError, OdeSystem, Output, PiController, PostStep, Rk4,
    Rk4Step, Rk45, Rk45Options, Stats, StepOptions, Stepper, Tolerances,
};

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn with_tol(rtol: f64, atol: AbsTol) -> Result<Rk45, OdeError> {
    Rk45::new(2, Rk45Options::with_tol(Tolerances { rtol, atol }))
}

#[test]
fn non_positive_or_non_finite_tolerances() {
    for rtol in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        let err = with_tol(rtol, 1e-6.into()).unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidTolerance { name: "rtol", index: 0, value, .. } if value.to_bits() == rtol.to_bits()),
            "{err:?}"
        );
    }
    for atol in [0.0, -1.0, f64::NAN] {
        let err = with_tol(1e-3, atol.into()).unwrap_err();
        assert!(
            matches!(
                err,
                OdeError::InvalidTolerance {
                    name: "atol",
                    index: 0,
                    ..
                }
            ),
            "{err:?}"
        );
    }
    // Per component: the bad component is named.
    let err = with_tol(1e-3, vec![1e-6, f64::INFINITY].into()).unwrap_err();
    assert!(
        matches!(
            err,
            OdeError::InvalidTolerance {
                name: "atol",
                index: 1,
                ..
            }
        ),
        "{err:?}"
    );
    let err = with_tol(1e-3, vec![1e-6; 3].into()).unwrap_err();
    assert_eq!(
        err,
        OdeError::StateLength {
            what: "atol",
            expected: 2,
            found: 3
        }
    );
    assert!(with_tol(1e-3, vec![1e-6, 1e-9].into()).is_ok());
}

#[test]
fn bad_step_sizes_and_bounds() {
    let make = |o: Rk45Options| Rk45::new(1, o).unwrap_err();
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = make(Rk45Options {
            step: StepOptions {
                h_init: Some(h),
                ..Default::default()
            },
            ..Default::default()
        });
        assert!(
            matches!(err, OdeError::InvalidStepSize { name: "h_init", .. }),
            "{err:?}"
        );
    }
    for h in [0.0, -1.0, f64::NAN] {
        let err = make(Rk45Options {
            step: StepOptions {
                h_max: h,
                ..Default::default()
            },
            ..Default::default()
        });
        assert!(
            matches!(err, OdeError::InvalidStepSize { name: "h_max", .. }),
            "{err:?}"
        );
    }
    for h in [-1e-9, f64::NAN, f64::INFINITY] {
        let err = make(Rk45Options {
            step: StepOptions {
                h_min: h,
                ..Default::default()
            },
            ..Default::default()
        });
        assert!(
            matches!(err, OdeError::InvalidStepSize { name: "h_min", .. }),
            "{err:?}"
        );
    }
    let err = make(Rk45Options {
        step: StepOptions {
            h_min: 0.1,
            h_max: 0.01,
            ..Default::default()
        },
        ..Default::default()
    });
    assert_eq!(
        err,
        OdeError::StepBounds {
            h_min: 0.1,
            h_max: 0.01
        }
    );
    for h in [0.0, -0.1, f64::NAN] {
        let err = Rk4::new(1, Rk4Step::Size(h)).unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidStepSize { name: "h", .. }),
            "{err:?}"
        );
    }
    let err = Rk4::new(1, Rk4Step::Steps(0)).unwrap_err();
    assert!(
        matches!(err, OdeError::InvalidStepSize { name: "steps", .. }),
        "{err:?}"
    );
}

#[test]
fn controller_parameters_out_of_range() {
    let bad = [
        PiController {
            safety: 1.5,
            ..Default::default()
        },
        PiController {
            fac_min: 0.0,
            ..Default::default()
        },
        PiController {
            fac_max: 0.5,
            ..Default::default()
        },
        PiController {
            beta: 0.3,
            ..Default::default()
        },
    ];
    for controller in bad {
        let err = Rk45::new(
            1,
            Rk45Options {
                controller,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(matches!(err, OdeError::InvalidController { .. }), "{err:?}");
    }
}

#[test]
fn non_finite_span_or_initial_state() {
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let err = Integrator::new()
        .run(&mut decay(), &mut st, 0.0, &[1.0], f64::NAN)
        .unwrap_err();
    assert!(
        matches!(err, OdeError::InvalidSpan { t0: 0.0, .. }),
        "{err:?}"
    );
    let err = Integrator::new()
        .run(&mut decay(), &mut st, 0.0, &[f64::INFINITY], 1.0)
        .unwrap_err();
    assert!(
        matches!(
            err,
            OdeError::NonFiniteState {
                what: "y0",
                index: 0,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn wrong_state_length() {
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let err = Integrator::new()
        .run(&mut decay(), &mut st, 0.0, &[1.0, 2.0], 1.0)
        .unwrap_err();
    assert_eq!(
        err,
        OdeError::StateLength {
            what: "y0",
            expected: 1,
            found: 2
        }
    );
    // A stepper sized for another dimension than the system.
    let mut sys2 = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| d.copy_from_slice(y));
    for err in [
        Integrator::new()
            .run(&mut sys2, &mut st, 0.0, &[1.0, 2.0], 1.0)
            .unwrap_err(),
        Integrator::new()
            .run(
                &mut sys2,
                &mut Rk4::new(1, Rk4Step::Steps(4)).unwrap(),
                0.0,
                &[1.0, 2.0],
                1.0,
            )
            .unwrap_err(),
    ] {
        assert!(
            matches!(
                err,
                OdeError::StateLength {
                    expected: 1,
                    found: 2,
                    ..
                }
            ),
            "{err:?}"
        );
    }
}

#[test]
fn nan_derivative_at_the_initial_state_reports_t0() {
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = f64::NAN);
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let err = Integrator::new()
        .run(&mut sys, &mut st, 0.25, &[1.0], 1.0)
        .unwrap_err();
    assert!(
        matches!(
            err,
            OdeError::NonFiniteDerivative {
                t: 0.25,
                index: 0,
                ..
            }
        ),
        "{err:?}"
    );
    let mut st = Rk4::new(1, Rk4Step::Steps(3)).unwrap();
    let err = Integrator::new()
        .run(&mut sys, &mut st, 0.25, &[1.0], 1.0)
        .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { t: 0.25, .. }),
        "{err:?}"
    );
}

#[test]
fn derivative_that_stays_nan_errors_out_with_its_time() {
    // f is NaN for every t > 1: no step size helps past t = 1.
    let mut sys = FnSystem::new(1, |t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = if t > 1.0 { f64::INFINITY } else { -y[0] };
    });
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let err = Integrator::new()
        .run(&mut sys, &mut st, 0.0, &[1.0], 2.0)
        .unwrap_err();
    let OdeError::NonFiniteDerivative { t, index: 0, value } = err else {
        panic!("{err:?}");
    };
    assert!(t > 1.0 && t <= 2.0, "t = {t}");
    assert_eq!(value, f64::INFINITY);
}

#[test]
fn step_size_below_h_min() {
    // y' = y², y(0) = 1: y = 1/(1 - t) blows up at t = 1, so the controller's
    // steps shrink like (1 - t) and soon fall under h_min = 1e-6.
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = y[0] * y[0]);
    let opts = Rk45Options {
        step: StepOptions {
            h_min: 1e-6,
            ..Default::default()
        },
        ..Default::default()
    };
    let err = Integrator::new()
        .run(&mut sys, &mut Rk45::new(1, opts).unwrap(), 0.0, &[1.0], 2.0)
        .unwrap_err();
    let OdeError::StepSizeTooSmall { t, h, h_min } = err else {
        panic!("{err:?}");
    };
    assert_eq!(h_min, 1e-6);
    assert!(h.abs() < 1e-6 && h > 0.0);
    assert!(t < 1.0 && t > 0.99, "t = {t}");
}

#[test]
fn step_size_underflow_without_h_min() {
    // The same blow-up with the default h_min = 0: the round-off floor
    // 10·eps·|t| (≈ 2.2e-15 near t = 1) stops it, before y (~1e15 there)
    // overflows.
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = y[0] * y[0]);
    let err = Integrator::new()
        .run(
            &mut sys,
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            2.0,
        )
        .unwrap_err();
    let OdeError::StepSizeTooSmall { t, h, h_min } = err else {
        panic!("{err:?}");
    };
    assert_eq!(h_min, 10.0 * f64::EPSILON * t);
    assert!(h.abs() < h_min);
    // The numerical solution blows up where the exact one does, up to the
    // global error in the blow-up time, of the order of rtol = 1e-3.
    assert!(t < 1.0 && 1.0 - t < 1e-3, "t = {t}");
}

#[test]
fn too_many_steps() {
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let err = Integrator::new()
        .max_steps(10)
        .run(&mut decay(), &mut st, 0.0, &[1.0], 1e4)
        .unwrap_err();
    let OdeError::TooManySteps { t, max_steps: 10 } = err else {
        panic!("{err:?}");
    };
    assert!(t > 0.0 && t < 1e4);
}

#[test]
fn output_times_outside_the_span() {
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let mut run = |times: Vec<f64>, t_end: f64| {
        Integrator::new()
            .output(Output::Times(times))
            .run(&mut decay(), &mut st, 0.0, &[1.0], t_end)
            .unwrap_err()
    };
    assert_eq!(
        run(vec![-0.1, 0.5], 1.0),
        OdeError::OutputTimeOutsideSpan {
            index: 0,
            time: -0.1,
            t0: 0.0,
            t_end: 1.0
        }
    );
    assert!(matches!(
        run(vec![0.5, 1.5], 1.0),
        OdeError::OutputTimeOutsideSpan { index: 1, .. }
    ));
    // Backwards: the span is [-1, 0].
    assert!(matches!(
        run(vec![-0.5, 0.5], -1.0),
        OdeError::OutputTimeOutsideSpan { index: 1, .. }
    ));
    assert!(matches!(
        run(vec![f64::NAN], 1.0),
        OdeError::OutputTimeOutsideSpan { index: 0, .. }
    ));
}

#[test]
fn output_times_not_monotonic() {
    let mut st = Rk45::new(1, Rk45Options::default()).unwrap();
    let mut run = |times: Vec<f64>, t_end: f64| {
        Integrator::new()
            .output(Output::Times(times))
            .run(&mut decay(), &mut st, 0.0, &[1.0], t_end)
            .unwrap_err()
    };
    assert_eq!(
        run(vec![0.2, 0.6, 0.4], 1.0),
        OdeError::OutputTimesNotMonotonic {
            index: 2,
            time: 0.4,
            previous: 0.6
        }
    );
    // A repeated time is not strictly monotonic.
    assert!(matches!(
        run(vec![0.2, 0.2], 1.0),
        OdeError::OutputTimesNotMonotonic { index: 1, .. }
    ));
    // Increasing times for a backward integration.
    assert!(matches!(
        run(vec![-0.8, -0.2], -1.0),
        OdeError::OutputTimesNotMonotonic { index: 1, .. }
    ));
}

#[test]
fn bad_output_interval() {
    for dt in [0.0, -0.1, f64::NAN] {
        let err = Integrator::new()
            .output(Output::Interval(dt))
            .run(
                &mut decay(),
                &mut Rk45::new(1, Rk45Options::default()).unwrap(),
                0.0,
                &[1.0],
                1.0,
            )
            .unwrap_err();
        assert!(
            matches!(
                err,
                OdeError::InvalidStepSize {
                    name: "output interval",
                    ..
                }
            ),
            "{err:?}"
        );
    }
}

#[test]
fn non_finite_event_function() {
    let err = Integrator::new()
        .event(Event::new(|t, _y| if t > 0.5 { f64::NAN } else { 1.0 }))
        .run(
            &mut decay(),
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            1.0,
        )
        .unwrap_err();
    let OdeError::NonFiniteEvent { index: 0, t, .. } = err else {
        panic!("{err:?}");
    };
    assert!(t > 0.5);
}

/// A stepper without dense output (only `step` implemented).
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
        let h = (t_end - t).clamp(-0.1, 0.1);
        y.iter_mut().zip(&self.0).for_each(|(y, f)| *y += h * f);
        Ok(if (t_end - t).abs() <= 0.1 {
            t_end
        } else {
            t + h
        })
    }
}

#[test]
fn dense_output_requested_of_a_stepper_without_it() {
    let err = Integrator::new()
        .output(Output::Times(vec![0.55]))
        .run(&mut decay(), &mut Euler(vec![0.0]), 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert_eq!(err, OdeError::DenseOutputUnavailable);
    let err = Integrator::new()
        .event(Event::new(|_t, y| y[0] - 0.5))
        .run(&mut decay(), &mut Euler(vec![0.0]), 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert_eq!(err, OdeError::DenseOutputUnavailable);
}

/// A broken user stepper that never advances.
struct Stuck;

impl Stepper for Stuck {
    fn step(
        &mut self,
        _sys: &mut dyn OdeSystem,
        t: f64,
        _y: &mut [f64],
        _t_end: f64,
        _stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        Ok(t)
    }
}

#[test]
fn a_stepper_that_does_not_advance_is_caught() {
    let err = Integrator::new()
        .run(&mut decay(), &mut Stuck, 0.0, &[1.0], 1.0)
        .unwrap_err();
    assert_eq!(
        err,
        OdeError::StepperNoProgress {
            t: 0.0,
            t_new: 0.0,
            t_end: 1.0
        }
    );
}

#[test]
fn errors_from_the_system_and_the_hook_are_passed_through() {
    struct Failing;
    impl OdeSystem for Failing {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
            if t > 0.5 {
                return Err(kane::EvalError::NonFiniteInput {
                    source_name: "test force".into(),
                    t,
                }
                .into());
            }
            d[0] = -y[0];
            Ok(())
        }
    }
    let err = Integrator::new()
        .run(
            &mut Failing,
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            1.0,
        )
        .unwrap_err();
    assert!(
        matches!(Error::from(err.clone()), Error::Eval(kane::EvalError::NonFiniteInput { t, .. }) if t > 0.5),
        "{err:?}"
    );

    let err = Integrator::new()
        .post_step(|_t, y| {
            y[0] = f64::NAN;
            Ok(PostStep::Modified)
        })
        .run(
            &mut decay(),
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            1.0,
        )
        .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteAfterHook { index: 0, .. }),
        "{err:?}"
    );
    let err = Integrator::new()
        .post_step(|_t, _y| Err(kane::BuildError::EmptyModel.into()))
        .run(
            &mut decay(),
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            1.0,
        )
        .unwrap_err();
    assert_eq!(Error::from(err), Error::Build(kane::BuildError::EmptyModel));
}

#[test]
fn rk4_step_too_small_to_resolve_is_an_error_not_one_giant_step() {
    // h = 1e-320 on [0, 10]: 10/h overflows to an infinite step count. This
    // used to give h = 0, which `step` took as "the rest of the span": one
    // step of 10, silently.
    let run = |spec: Rk4Step, t0: f64, t_end: f64| {
        Integrator::new().output(Output::Final).run(
            &mut decay(),
            &mut Rk4::new(1, spec).unwrap(),
            t0,
            &[1.0],
            t_end,
        )
    };
    let err = run(Rk4Step::Size(1e-320), 0.0, 10.0).unwrap_err();
    assert!(
        matches!(err, OdeError::FixedStepTooSmall { name: "h", value, steps, .. }
            if value == 1e-320 && steps.is_infinite()),
        "{err:?}"
    );
    // A finite count, but steps below the resolution of t (10·2^-53 is
    // below 4·eps·10).
    let err = run(Rk4Step::Steps(usize::MAX), 0.0, 10.0).unwrap_err();
    assert!(
        matches!(err, OdeError::FixedStepTooSmall { name: "steps", .. }),
        "{err:?}"
    );
    // 1e-8 is a tenth of the spacing of doubles near 1e9: t + h == t.
    let err = run(Rk4Step::Size(1e-8), 1e9, 1e9 + 1.0).unwrap_err();
    assert!(
        matches!(err, OdeError::FixedStepTooSmall { name: "h", h_min, .. } if h_min > 1e-8),
        "{err:?}"
    );
    // Backwards too.
    let err = run(Rk4Step::Size(1e-320), 10.0, 0.0).unwrap_err();
    assert!(matches!(err, OdeError::FixedStepTooSmall { .. }), "{err:?}");
    // The stepper alone, without the driver, fails the same way in `init`.
    let mut st = Rk4::new(1, Rk4Step::Size(1e-320)).unwrap();
    let err = st.init(&mut decay(), 0.0, &[1.0], 10.0).unwrap_err();
    assert!(matches!(err, OdeError::FixedStepTooSmall { .. }), "{err:?}");
    // A step just above the bound is accepted.
    let sol = run(Rk4Step::Size(0.5), 0.0, 10.0).unwrap();
    assert_eq!(sol.stats.accepted_steps, 20);
}

#[test]
fn interval_output_with_an_absurd_count_is_an_error_not_a_panic() {
    // dt = 1e-300 used to panic with "capacity overflow" while building the
    // list of 1e301 output times; a subnormal dt makes span/dt infinite.
    for dt in [1e-300, 1e-320, 1e-7] {
        let err = Integrator::new()
            .output(Output::Interval(dt))
            .run(
                &mut decay(),
                &mut Rk45::new(1, Rk45Options::default()).unwrap(),
                0.0,
                &[1.0],
                10.0,
            )
            .unwrap_err();
        assert!(
            matches!(err, OdeError::TooManyOutputs { max, count, .. }
                if max == Output::MAX_INTERVAL_OUTPUTS && count > max as f64),
            "{dt}: {err:?}"
        );
    }
}

#[test]
fn span_too_long_for_f64_is_invalid() {
    // t0 and t_end are finite, t_end − t0 is not: an Interval output used to
    // panic (capacity overflow), an adaptive run to spin to max_steps.
    for output in [Output::Final, Output::Interval(1.0)] {
        let err = Integrator::new()
            .output(output)
            .run(
                &mut decay(),
                &mut Rk45::new(1, Rk45Options::default()).unwrap(),
                -1e308,
                &[1.0],
                1e308,
            )
            .unwrap_err();
        assert!(matches!(err, OdeError::InvalidSpan { .. }), "{err:?}");
    }
}

#[test]
fn stepper_dimension_too_large_to_allocate_is_an_error_not_a_panic() {
    // `vec![0.0; 7 * dim]` used to overflow (wrapping in release) and
    // `vec![0.0; dim]` to panic with "capacity overflow".
    for dim in [usize::MAX, usize::MAX / 7 + 1, 1 << 61] {
        let err = Rk45::new(dim, Rk45Options::default()).unwrap_err();
        assert!(
            matches!(err, OdeError::DimensionTooLarge { what: "Rk45", dim: d } if d == dim),
            "{err:?}"
        );
        let err = Rk4::new(dim, Rk4Step::Steps(10)).unwrap_err();
        assert!(
            matches!(err, OdeError::DimensionTooLarge { what: "Rk4", dim: d } if d == dim),
            "{err:?}"
        );
    }
}

#[test]
fn projected_hook_that_leaves_nan_is_caught() {
    let err = Integrator::new()
        .post_step(|t, y| {
            if t > 0.5 {
                y[0] = f64::NAN;
            }
            Ok(PostStep::Projected)
        })
        .run(
            &mut decay(),
            &mut Rk45::new(1, Rk45Options::default()).unwrap(),
            0.0,
            &[1.0],
            1.0,
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            OdeError::NonFiniteAfterHook { t, index: 0, .. } if t > 0.5
        ),
        "{err:?}"
    );
}
