//! Backward integration and state types.

use super::*;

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
