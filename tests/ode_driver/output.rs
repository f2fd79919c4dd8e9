//! Dense output, requested times and output intervals.

use super::*;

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
