//! Output times, intervals, events and dense output.

use super::*;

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
