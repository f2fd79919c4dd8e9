//! Wrong states, NaN derivatives and step-size failures.

use super::*;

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
