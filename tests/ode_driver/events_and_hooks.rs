//! Rejected stages, events and post-step hooks.

use super::*;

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
