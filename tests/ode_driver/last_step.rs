//! The last step and the initial step probe.

use super::*;

/// y' = 0: the error estimate is 0, so the step grows by fac_max = 10 and is
/// capped at h_max = 1; the remaining span decides the last steps.
fn constant_steps(t_end: f64) -> Vec<f64> {
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = 0.0);
    let opts = Rk45Options {
        step: StepOptions {
            h_init: Some(1.0),
            h_max: 1.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut st = Rk45::new(1, opts).unwrap();
    Integrator::new()
        .run(&mut sys, &mut st, 0.0, &[1.0], t_end)
        .unwrap()
        .t
}

#[test]
fn last_step_is_stretched_rather_than_followed_by_a_sliver() {
    // 0.05 left after t = 10 with h = 1: the step to 9 is followed by one
    // stretched step of 1.05, not by 1 and 0.05.
    let t = constant_steps(10.05);
    let mut want: Vec<f64> = (0..=9).map(f64::from).collect();
    want.push(10.05);
    assert_eq!(t, want);
}

#[test]
fn last_step_is_split_when_stretching_would_be_too_much() {
    // 1.5 left after t = 9 with h = 1: two steps of 0.75.
    let t = constant_steps(10.5);
    let mut want: Vec<f64> = (0..=9).map(f64::from).collect();
    want.extend([9.75, 10.5]);
    assert_eq!(t, want);
}

/// The Arenstorf system's right-hand side, which records every evaluation time.
fn arenstorf_recording(
    log: &RefCell<Vec<f64>>,
) -> FnSystem<impl FnMut(f64, &[f64], &mut [f64]) + '_> {
    const MU: f64 = 0.012277471;
    FnSystem::new(4, move |t: f64, y: &[f64], d: &mut [f64]| {
        log.borrow_mut().push(t);
        let mu1 = 1.0 - MU;
        let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
        let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
        d[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
    })
}

const Y0_ARENSTORF: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];

#[test]
fn last_step_lands_exactly_on_t_end_and_nothing_is_evaluated_beyond() {
    for &t_end in &[17.0652165601579625588917206249, -3.3, 0.123] {
        let log = RefCell::new(Vec::new());
        let mut sys = arenstorf_recording(&log);
        let sol = Integrator::new()
            .run(
                &mut sys,
                &mut rk45(4, 1e-8, 1e-8),
                0.0,
                &Y0_ARENSTORF,
                t_end,
            )
            .unwrap();
        assert_eq!(*sol.t.last().unwrap(), t_end);
        assert_eq!(sol.t_final, t_end);
        let (lo, hi) = if t_end > 0.0 {
            (0.0, t_end)
        } else {
            (t_end, 0.0)
        };
        assert!(log.borrow().iter().all(|&t| (lo..=hi).contains(&t)));
        // No sliver: the last step is not much shorter than the one before
        // (the split rule keeps it >= half of the proposed step).
        let n = sol.len();
        if n >= 3 {
            let last = (sol.t[n - 1] - sol.t[n - 2]).abs();
            let prev = (sol.t[n - 2] - sol.t[n - 3]).abs();
            assert!(last > 0.1 * prev, "last step {last} after {prev}");
        }
    }
}

#[test]
fn initial_step_probe_stays_inside_a_short_span() {
    // Hairer's h0 = 0.01·‖y0‖/‖f0‖ ≈ 0.01 here, ten times the span.
    let log = RefCell::new(Vec::new());
    let mut sys = FnSystem::new(1, |t: f64, y: &[f64], d: &mut [f64]| {
        log.borrow_mut().push(t);
        d[0] = -y[0];
    });
    let sol = Integrator::new()
        .run(&mut sys, &mut rk45(1, 1e-3, 1e-6), 0.0, &[1.0], 1e-3)
        .unwrap();
    assert!(
        log.borrow().iter().all(|&t| (0.0..=1e-3).contains(&t)),
        "{:?}",
        log.borrow()
    );
    assert!((sol.y_final[0] - (-1e-3f64).exp()).abs() < 1e-9);
}

#[test]
fn initial_step_probe_and_steps_stay_under_h_max() {
    let h_max = 1e-3;
    let log = RefCell::new(Vec::new());
    let mut sys = arenstorf_recording(&log);
    let opts = Rk45Options {
        step: StepOptions {
            h_max,
            ..Default::default()
        },
        ..Default::default()
    };
    let sol = Integrator::new()
        .run(
            &mut sys,
            &mut Rk45::new(4, opts).unwrap(),
            0.0,
            &Y0_ARENSTORF,
            0.1,
        )
        .unwrap();
    // Evaluation 0 is f(t0), evaluation 1 the probe.
    assert!(log.borrow()[1] <= h_max, "probe at {}", log.borrow()[1]);
    for w in sol.t.windows(2) {
        assert!(w[1] - w[0] <= h_max * (1.0 + 1e-12));
    }
}
