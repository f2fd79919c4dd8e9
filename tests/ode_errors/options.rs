//! Invalid tolerances, step sizes, controller parameters and spans.

use super::*;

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
