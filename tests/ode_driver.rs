//! The driver: output modes, dense output, step landing, initial-step
//! probe, NaN handling, post-step hook, events, backward integration and
//! nalgebra states.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use std::cell::RefCell;

use kane::ode::{
    Direction, Event, FnSystem, Integrator, Output, PostStep, Rk4, Rk4Step, Rk45, Rk45Options,
    StepOptions, Termination, Tolerances,
};

fn rk45(dim: usize, rtol: f64, atol: f64) -> Rk45 {
    let opts = Rk45Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    });
    Rk45::new(dim, opts).unwrap()
}

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -y[0];
    })
}

#[test]
fn dense_output_between_steps_matches_the_exact_solution() {
    let rtol = 1e-6;
    let times: Vec<f64> = (1..=1000).map(|i| 5.0 * i as f64 / 1000.0).collect();
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .run(&mut decay(), &mut rk45(1, rtol, 1e-12), 0.0, &[1.0], 5.0)
        .unwrap();
    assert_eq!(sol.t, times);
    let worst = sol
        .iter()
        .map(|(t, y)| ((y[0] - (-t).exp()) / (-t).exp()).abs())
        .fold(0.0, f64::max);
    // Each step's estimated local error is <= rtol·|y| (atol is negligible);
    // the interpolant's local error is of the order of that fourth-order
    // estimate, and the step values carry the (much smaller, fifth-order)
    // global error. So the relative error stays below rtol.
    assert!(worst < rtol, "worst relative error {worst}");
    assert!(sol.stats.accepted_steps < 100, "{:?}", sol.stats);
}

#[test]
fn requested_times_do_not_change_the_step_sequence() {
    let run = |output: Output| {
        Integrator::new()
            .output(output)
            .run(
                &mut oscillator(),
                &mut rk45(2, 1e-7, 1e-9),
                0.0,
                &[1.0, 0.0],
                20.0,
            )
            .unwrap()
    };
    let times: Vec<f64> = (0..1000).map(|i| 20.0 * i as f64 / 1000.0).collect();
    let plain = run(Output::Final);
    let dense = run(Output::Times(times));
    let steps = run(Output::Steps);
    assert_eq!(dense.len(), 1000);
    assert_eq!(plain.stats, dense.stats);
    assert_eq!(plain.stats, steps.stats);
    // Bitwise: the same steps were taken.
    assert_eq!(plain.y_final, dense.y_final);
    assert_eq!(steps.len(), steps.stats.accepted_steps + 1);
    assert!(dense.stats.accepted_steps < 200);
}

#[test]
fn uniform_output_interval_includes_t_end() {
    let run = |dt: f64| {
        Integrator::new()
            .output(Output::Interval(dt))
            .run(&mut decay(), &mut rk45(1, 1e-8, 1e-10), 0.0, &[1.0], 1.0)
            .unwrap()
    };
    assert_eq!(run(0.3).t, [0.0, 0.3, 0.6, 0.8999999999999999, 1.0]);
    assert_eq!(run(0.25).t, [0.0, 0.25, 0.5, 0.75, 1.0]);
    let tenth = run(0.1);
    assert_eq!(tenth.len(), 11);
    assert_eq!(*tenth.t.last().unwrap(), 1.0);
    for (t, y) in tenth.iter() {
        // rtol 1e-8 per step on a contractive problem.
        assert!((y[0] - (-t).exp()).abs() < 1e-8);
    }
}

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

#[test]
fn nan_in_a_trial_stage_rejects_the_step_without_poisoning_the_solution() {
    // y' = -y has y > 0 for ever; only an overlong trial step reaches y < 0,
    // where this right-hand side returns NaN.
    let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = if y[0] < 0.0 { f64::NAN } else { -y[0] };
    });
    let opts = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 1e-8,
                atol: 1e-12.into(),
            },
            h_init: Some(5.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let sol = Integrator::new()
        .run(
            &mut sys,
            &mut Rk45::new(1, opts).unwrap(),
            0.0,
            &[1.0],
            10.0,
        )
        .unwrap();
    assert!(sol.stats.rejected_steps >= 1);
    assert!(sol.y.iter().all(|v| v.is_finite()));
    // Accuracy as for rtol 1e-8 (relative error of a contractive problem
    // stays at the per-step tolerance times a few).
    let exact = (-10.0f64).exp();
    assert!(((sol.y_final[0] - exact) / exact).abs() < 1e-6);
}

#[test]
fn falling_point_hits_the_ground_at_sqrt_2h_over_g() {
    // x'' = -g from height h at rest: x = h - g t²/2, a quadratic that
    // DOPRI5 (order 5) and its interpolant (order 4) reproduce exactly, so
    // only the root finder (machine precision) and round-off remain.
    let (h, g): (f64, f64) = (10.0, 9.81);
    let mut sys = FnSystem::new(2, move |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -g;
    });
    let sol = Integrator::new()
        .event(
            Event::new(|_t, y| y[0])
                .direction(Direction::Falling)
                .terminal(),
        )
        .run(&mut sys, &mut rk45(2, 1e-3, 1e-6), 0.0, &[h, 0.0], 100.0)
        .unwrap();
    let t_hit = (2.0 * h / g).sqrt();
    let Termination::Event { index: 0, t } = sol.termination else {
        panic!("{:?}", sol.termination);
    };
    assert!((t - t_hit).abs() < 1e-10, "t = {t}, exact {t_hit}");
    assert_eq!(sol.t_final, t);
    assert_eq!(*sol.t.last().unwrap(), t);
    assert_eq!(sol.events.len(), 1);
    // At the root x = 0 up to |v|·δt, v = -g t_hit.
    assert!(sol.y_final[0].abs() < 1e-9);
    assert!((sol.y_final[1] + g * t_hit).abs() < 1e-9);
}

#[test]
fn reported_events_are_located_and_filtered_by_direction() {
    // x = cos t: zeros at π/2 (falling), 3π/2 (rising), 5π/2 (falling) in [0, 10].
    let run = |dir: Direction| {
        Integrator::new()
            .output(Output::Final)
            .event(Event::new(|_t, y| y[0]).direction(dir))
            .run(
                &mut oscillator(),
                &mut rk45(2, 1e-10, 1e-10),
                0.0,
                &[1.0, 0.0],
                10.0,
            )
            .unwrap()
    };
    let pi = std::f64::consts::PI;
    let all = run(Direction::Any);
    assert_eq!(all.termination, Termination::Completed);
    let ts: Vec<f64> = all.events.iter().map(|e| e.t).collect();
    assert_eq!(ts.len(), 3);
    for (k, t) in ts.iter().enumerate() {
        let exact = pi / 2.0 + k as f64 * pi;
        // Timing error = value error / |x'| with |x'| = 1 at the zeros; the
        // global error at tol 1e-10 over [0, 10] is ~1e-9 (see the
        // tolerance-proportionality test: ~3e-10 at 1e-10).
        assert!((t - exact).abs() < 1e-8, "event {k}: {t} vs {exact}");
        assert!(all.events[k].y[0].abs() < 1e-8);
        assert!((all.events[k].y[1] - (-exact.sin())).abs() < 1e-8);
    }
    let falling: Vec<f64> = run(Direction::Falling).events.iter().map(|e| e.t).collect();
    assert_eq!(falling.len(), 2);
    assert!((falling[1] - 2.5 * pi).abs() < 1e-8);
    let rising = run(Direction::Rising).events;
    assert_eq!(rising.len(), 1);
    assert!((rising[0].t - 1.5 * pi).abs() < 1e-8);
}

#[test]
fn projection_hook_refreshes_the_stale_fsal_derivative() {
    // y' = -y; the hook doubles y once, at the first step end past t = 1.
    // Whatever that time, afterwards y = 2 e^{-t} exactly. Reusing the cached
    // f(t, y) of the undoubled state would start the next step with half the
    // true slope: an O(h) error in the first stage.
    let rtol = 1e-9;
    let mut done = false;
    let sol = Integrator::new()
        .output(Output::Final)
        .post_step(|t, y| {
            if t > 1.0 && !done {
                done = true;
                y[0] *= 2.0;
                return Ok(PostStep::Modified);
            }
            Ok(PostStep::Continue)
        })
        .run(&mut decay(), &mut rk45(1, rtol, 1e-14), 0.0, &[1.0], 3.0)
        .unwrap();
    let exact = 2.0 * (-3.0f64).exp();
    // Relative error of y' = -y accumulates as the sum of per-step relative
    // errors, each <= rtol.
    let bound = rtol * sol.stats.accepted_steps as f64;
    assert!(((sol.y_final[0] - exact) / exact).abs() < bound);
    // The stale derivative would also show as a burst of rejections.
    assert!(sol.stats.rejected_steps <= 2, "{:?}", sol.stats);
}

#[test]
fn normalizing_hook_keeps_the_state_on_the_unit_circle() {
    // The quaternion use case in two dimensions: rotation y' = (-y₂, y₁).
    let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = -y[1];
        d[1] = y[0];
    });
    let sol = Integrator::new()
        .post_step(|_t, y| {
            let r = y[0].hypot(y[1]);
            y[0] /= r;
            y[1] /= r;
            Ok(PostStep::Modified)
        })
        .run(&mut sys, &mut rk45(2, 1e-6, 1e-8), 0.0, &[1.0, 0.0], 50.0)
        .unwrap();
    for (_, y) in sol.iter() {
        // Division by the norm is exact to a few ulps.
        assert!((y[0].hypot(y[1]) - 1.0).abs() < 4.0 * f64::EPSILON);
    }
    // The phase error is the integrator's: tolerance 1e-6 per step, ~100 steps.
    assert!((sol.y_final[0] - 50f64.cos()).abs() < 1e-4);
}

#[test]
fn hook_can_stop_the_integration() {
    let sol = Integrator::new()
        .post_step(|t, _y| {
            Ok(if t >= 1.0 {
                PostStep::Stop
            } else {
                PostStep::Continue
            })
        })
        .run(&mut decay(), &mut rk45(1, 1e-6, 1e-9), 0.0, &[1.0], 10.0)
        .unwrap();
    let Termination::Stopped { t } = sol.termination else {
        panic!("{:?}", sol.termination);
    };
    assert!((1.0..10.0).contains(&t));
    // It stopped at the first step end past 1.
    assert!(sol.t[sol.len() - 2] < 1.0);
    assert_eq!(sol.t_final, t);
}

#[test]
fn backward_integration_with_rk45_and_rk4() {
    let e1 = (-1.0f64).exp();
    let times = vec![1.0, 0.75, 0.5, 0.0];
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .run(&mut decay(), &mut rk45(1, 1e-10, 1e-12), 1.0, &[e1], 0.0)
        .unwrap();
    assert_eq!(sol.t, times);
    for (t, y) in sol.iter() {
        // Backwards y' = -y grows (by e over the span): relative error
        // ~ steps · rtol.
        assert!(((y[0] - (-t).exp()) / (-t).exp()).abs() < 1e-8, "t = {t}");
    }
    let mut st = Rk4::new(1, Rk4Step::Size(0.01)).unwrap();
    let sol = Integrator::new()
        .output(Output::Times(times.clone()))
        .run(&mut decay(), &mut st, 1.0, &[e1], 0.0)
        .unwrap();
    assert_eq!(sol.stats.accepted_steps, 100);
    // RK4 global error at h = 0.01: ~ h⁴/120 · t · e^t ≈ 2e-12 at the step
    // points; the cubic Hermite interpolant adds h⁴/384 · max|y''''| ≈ 7e-11.
    for (t, y) in sol.iter() {
        assert!((y[0] - (-t).exp()).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn backward_terminal_event() {
    // Backwards from the impact state, the point rises to its apex at t = 0,
    // where the velocity -g t changes sign (negative to positive as t falls).
    let (h, g): (f64, f64) = (10.0, 9.81);
    let t_hit = (2.0 * h / g).sqrt();
    let mut sys = FnSystem::new(2, move |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -g;
    });
    let sol = Integrator::new()
        .event(
            Event::new(|_t, y| y[1])
                .direction(Direction::Rising)
                .terminal(),
        )
        .run(
            &mut sys,
            &mut rk45(2, 1e-3, 1e-6),
            t_hit,
            &[0.0, -g * t_hit],
            -5.0,
        )
        .unwrap();
    // Exact polynomial solution, as in the forward case.
    assert!(sol.t_final.abs() < 1e-10, "{}", sol.t_final);
    assert!((sol.y_final[0] - h).abs() < 1e-10);
}

#[test]
fn fixed_and_runtime_sized_nalgebra_states() {
    use nalgebra::{DVector, SVector, Vector2};
    struct Osc;
    impl kane::ode::OdeSystem for Osc {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), kane::ode::OdeError> {
            // Fixed-size arithmetic on the slice, no allocation.
            let y = Vector2::from_column_slice(y);
            let f = Vector2::new(y[1], -y[0]);
            d.copy_from_slice(f.as_slice());
            Ok(())
        }
    }
    let y0s = SVector::<f64, 2>::new(1.0, 0.0);
    let y0d = DVector::from_vec(vec![1.0, 0.0]);
    for y0 in [y0s.as_slice(), y0d.as_slice()] {
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut Osc, &mut rk45(2, 1e-9, 1e-9), 0.0, y0, 1.0)
            .unwrap();
        let y = SVector::<f64, 2>::from_column_slice(&sol.y_final);
        assert!((y - Vector2::new(1f64.cos(), -1f64.sin())).norm() < 1e-8);
    }
}

#[test]
fn projected_hook_costs_no_evaluation_and_modified_one_per_step() {
    // The rotation y' = (−y₂, y₁) with a hook that renormalizes y: f is
    // linear, so the projection changes f(t, y) only by round-off.
    let run_rk4 = |action: PostStep| {
        let mut sys = oscillator();
        Integrator::new()
            .output(Output::Final)
            .post_step(move |_t, y| {
                let r = y[0].hypot(y[1]);
                y[0] /= r;
                y[1] /= r;
                Ok(action)
            })
            .run(
                &mut sys,
                &mut Rk4::new(2, Rk4Step::Steps(10)).unwrap(),
                0.0,
                &[1.0, 0.0],
                1.0,
            )
            .unwrap()
    };
    let cont = run_rk4(PostStep::Continue);
    let proj = run_rk4(PostStep::Projected);
    let modi = run_rk4(PostStep::Modified);
    // One evaluation at t0, four per step (the fourth is the next step's k₁).
    assert_eq!(cont.stats.rhs_evaluations, 1 + 4 * 10);
    assert_eq!(proj.stats, cont.stats);
    assert_eq!(proj.y_final, cont.y_final);
    // Modified re-evaluates f at the projected state after every step.
    assert_eq!(modi.stats.rhs_evaluations, 1 + 5 * 10);

    let run_rk45 = |action: PostStep| {
        let mut sys = oscillator();
        Integrator::new()
            .output(Output::Final)
            .post_step(move |_t, y| {
                let r = y[0].hypot(y[1]);
                y[0] /= r;
                y[1] /= r;
                Ok(action)
            })
            .run(&mut sys, &mut rk45(2, 1e-8, 1e-10), 0.0, &[1.0, 0.0], 10.0)
            .unwrap()
    };
    let cont = run_rk45(PostStep::Continue);
    let proj = run_rk45(PostStep::Projected);
    let modi = run_rk45(PostStep::Modified);
    let attempts = |s: &kane::ode::Stats| s.accepted_steps + s.rejected_steps;
    // k₁ at t0 and the initial-step probe, then six evaluations per attempt.
    assert_eq!(cont.stats.rhs_evaluations, 2 + 6 * attempts(&cont.stats));
    assert_eq!(proj.stats, cont.stats);
    assert_eq!(proj.y_final, cont.y_final);
    assert_eq!(
        modi.stats.rhs_evaluations,
        2 + 6 * attempts(&modi.stats) + modi.stats.accepted_steps
    );
    for sol in [&proj, &modi] {
        assert!((sol.y_final[0] - 10f64.cos()).abs() < 1e-6);
        assert!((sol.y_final[0].hypot(sol.y_final[1]) - 1.0).abs() < 4.0 * f64::EPSILON);
    }
}

#[test]
fn projected_hook_state_is_seen_by_the_events() {
    // y' = 1 does not depend on y, so shifting y is a legitimate `Projected`.
    // The shift at the first step end past t = 1 jumps y over the event
    // level 5 (y goes from about 1 to 11): that is not a crossing along the
    // solution. If the event function were not re-evaluated on the new
    // state, the next step would see g go from y − 5 < 0 (before the shift)
    // to > 0 and report a spurious root.
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = 1.0);
    let mut shifted = false;
    let sol = Integrator::new()
        .post_step(|t, y| {
            if t > 1.0 && !shifted {
                shifted = true;
                y[0] += 10.0;
                return Ok(PostStep::Projected);
            }
            Ok(PostStep::Continue)
        })
        .event(Event::new(|_t, y| y[0] - 5.0))
        .run(&mut sys, &mut rk45(1, 1e-6, 1e-9), 0.0, &[0.0], 3.0)
        .unwrap();
    assert!(shifted);
    assert!(sol.events.is_empty(), "{:?}", sol.events);
    assert!((sol.y_final[0] - 13.0).abs() < 1e-9);
}

#[test]
fn uniform_output_interval_end_rule_backwards_and_short_spans() {
    let run = |dt: f64, t0: f64, t_end: f64| {
        Integrator::new()
            .output(Output::Interval(dt))
            .run(&mut decay(), &mut rk45(1, 1e-8, 1e-10), t0, &[1.0], t_end)
            .unwrap()
            .t
    };
    // Backwards: t0 − k dt, then t_end.
    let mut expected: Vec<f64> = (0..10).map(|k| 1.0 - k as f64 * 0.1).collect();
    expected.push(0.0);
    assert_eq!(run(0.1, 1.0, 0.0), expected);
    // Interval longer than the span: t0 and t_end.
    assert_eq!(run(2.0, 0.0, 1.0), [0.0, 1.0]);
    // A multiple within 1e-9 dt of t_end is replaced by it ...
    assert_eq!(run(1.0, 0.0, 1.0 + 1e-12), [0.0, 1.0 + 1e-12]);
    // ... also when it is t0 itself (span below 1e-9 dt) ...
    assert_eq!(run(1.0, 0.0, 1e-12), [0.0, 1e-12]);
    // ... but not farther away.
    assert_eq!(run(1.0, 0.0, 1.5), [0.0, 1.0, 1.5]);
    assert_eq!(run(1.0, 0.0, 2.0 + 1e-6), [0.0, 1.0, 2.0, 2.0 + 1e-6]);
    // An empty span records t0 once.
    assert_eq!(run(1.0, 3.0, 3.0), [3.0]);
    // A terminal event ends the uniform output at the root.
    let sol = Integrator::new()
        .output(Output::Interval(0.25))
        .event(Event::new(|t, _y| t - 0.6).terminal())
        .run(&mut decay(), &mut rk45(1, 1e-8, 1e-10), 0.0, &[1.0], 1.0)
        .unwrap();
    assert_eq!(sol.t, [0.0, 0.25, 0.5]);
}

#[test]
fn y_at_is_none_past_the_end() {
    let sol = Integrator::new()
        .output(Output::Times(vec![0.0, 0.5, 1.0]))
        .run(&mut decay(), &mut rk45(1, 1e-8, 1e-10), 0.0, &[1.0], 1.0)
        .unwrap();
    assert_eq!(sol.y_at(0), Some(&[1.0][..]));
    assert_eq!(sol.y_at(2), Some(&sol.y_final[..]));
    assert_eq!(sol.y_at(3), None);
    assert_eq!(sol.y_at(usize::MAX), None);
}

#[test]
fn zero_dimensional_systems_run_with_every_output_and_events() {
    let mut sys = FnSystem::new(0, |_t: f64, _y: &[f64], _d: &mut [f64]| {});
    for output in [
        Output::Steps,
        Output::Times(vec![0.25, 0.5]),
        Output::Interval(0.1),
        Output::Final,
    ] {
        let sol = Integrator::new()
            .output(output.clone())
            .event(Event::new(|t, _y| t - 0.3))
            .run(&mut sys, &mut rk45(0, 1e-6, 1e-9), 0.0, &[], 1.0)
            .unwrap();
        assert_eq!(sol.t_final, 1.0, "{output:?}");
        assert!(sol.y.is_empty() && sol.y_final.is_empty());
        assert_eq!(sol.y_at(0), Some(&[][..]));
        assert_eq!(sol.y_at(sol.len()), None);
        assert_eq!(sol.iter().count(), sol.len());
        assert_eq!(sol.events.len(), 1);
        assert!((sol.events[0].t - 0.3).abs() < 1e-12);
        let sol = Integrator::new()
            .output(output)
            .run(
                &mut sys,
                &mut Rk4::new(0, Rk4Step::Steps(4)).unwrap(),
                0.0,
                &[],
                1.0,
            )
            .unwrap();
        assert_eq!(sol.t_final, 1.0);
    }
}

#[test]
fn rk4_step_times_are_t0_plus_k_h_and_the_state_advances_with_them() {
    // Step k ends at t0 + k h, not at an accumulated sum of h.
    let sol = Integrator::new()
        .run(
            &mut decay(),
            &mut Rk4::new(1, Rk4Step::Steps(7)).unwrap(),
            0.0,
            &[1.0],
            1.3,
        )
        .unwrap();
    let h = 1.3 / 7.0;
    for (k, &t) in sol.t.iter().enumerate().take(7) {
        assert_eq!(t, k as f64 * h);
    }
    assert_eq!(sol.t[7], 1.3);

    // Near t = 1e6 doubles are 2^-33 ≈ 1.16e-10 apart: h = 1e-9 is 8.6 of
    // those spacings, so t + h rounds to 9 of them. Integrating y' = 1 with the
    // nominal h while t advanced by the rounded one used to make y lag the
    // time by about 5%.
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = 1.0);
    let (t0, t_end) = (1e6, 1e6 + 1e-4);
    let sol = Integrator::new()
        .output(Output::Final)
        .max_steps(1_000_000)
        .run(
            &mut sys,
            &mut Rk4::new(1, Rk4Step::Size(1e-9)).unwrap(),
            t0,
            &[0.0],
            t_end,
        )
        .unwrap();
    assert_eq!(sol.t_final, t_end);
    let span = t_end - t0;
    assert!(
        ((sol.y_final[0] - span) / span).abs() < 1e-9,
        "{} vs {span}",
        sol.y_final[0]
    );
    // span/h is 1e5 up to the rounding of t_end: 1e5 or 1e5 + 1 steps.
    assert!(
        (100_000..=100_001).contains(&sol.stats.accepted_steps),
        "{:?}",
        sol.stats
    );
}
