//! Errors passed through, and limits that are errors rather than panics.

use super::*;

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
