//! End rules, short spans and zero-dimensional systems.

use super::*;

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
