//! Projected hooks: evaluation counts and what events see.

use super::*;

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
