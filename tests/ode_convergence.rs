//! Order of accuracy: RK4's global error, RK45's tolerance proportionality,
//! the DOPRI5 interpolant's local order, and a user-written stepper.

use kane::ode::{
    FnSystem, Integrator, OdeSystem, Output, Rk4, Rk4Step, Rk45, Rk45Options, Stats, StepOptions,
    Stepper, Tolerances,
};

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -y[0];
    })
}

/// Least-squares slope of log(err) against log(x).
fn log_slope(x: &[f64], err: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let le: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let me = le.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&le).map(|(a, b)| (a - mx) * (b - me)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

fn rk4_error<S: OdeSystem>(sys: &mut S, h: f64, y0: &[f64], t_end: f64, exact: &[f64]) -> f64 {
    let mut st = Rk4::new(y0.len(), Rk4Step::Size(h)).unwrap();
    let sol = Integrator::new()
        .output(Output::Final)
        .run(sys, &mut st, 0.0, y0, t_end)
        .unwrap();
    assert_eq!(sol.stats.accepted_steps, (t_end / h).round() as usize);
    sol.y_final
        .iter()
        .zip(exact)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Step sizes for the RK4 order tests: small enough that the O(h) relative
/// correction to the leading h⁴ error term is a few per cent, large enough
/// that the error (≥ 1e-11) is far above round-off (~1e-16 per step).
const HS: [f64; 5] = [0.1, 0.05, 0.025, 0.0125, 0.00625];

fn check_fourth_order(errs: &[f64]) {
    // Halving h divides the error by 2⁴ = 16; with the O(h) correction at
    // h ≤ 0.1 each ratio lies within ±10 % of 16.
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (14.4..17.6).contains(&ratio),
            "ratio {ratio}, errors {errs:?}"
        );
    }
    let slope = log_slope(&HS, errs);
    eprintln!("rk4 errors {errs:?}, slope {slope}");
    assert!((slope - 4.0).abs() < 0.1, "slope {slope}");
}

#[test]
fn rk4_global_error_is_fourth_order_on_exponential_decay() {
    let exact = [(-1.0f64).exp()];
    let errs: Vec<f64> = HS
        .iter()
        .map(|&h| rk4_error(&mut decay(), h, &[1.0], 1.0, &exact))
        .collect();
    check_fourth_order(&errs);
}

#[test]
fn rk4_global_error_is_fourth_order_on_harmonic_oscillator() {
    let t_end: f64 = 2.0;
    let exact = [t_end.cos(), -t_end.sin()];
    let errs: Vec<f64> = HS
        .iter()
        .map(|&h| rk4_error(&mut oscillator(), h, &[1.0, 0.0], t_end, &exact))
        .collect();
    check_fourth_order(&errs);
}

#[test]
fn rk4_step_count_gives_equal_steps_landing_on_t_end() {
    let mut st = Rk4::new(1, Rk4Step::Steps(7)).unwrap();
    let sol = Integrator::new()
        .run(&mut decay(), &mut st, 0.0, &[1.0], 1.3)
        .unwrap();
    assert_eq!(sol.len(), 8);
    assert_eq!(*sol.t.last().unwrap(), 1.3);
    for w in sol.t.windows(2) {
        // Equal steps up to the round-off of accumulating t.
        assert!((w[1] - w[0] - 1.3 / 7.0).abs() < 1e-15);
    }
    // One evaluation for the initial derivative, four per step.
    assert_eq!(sol.stats.rhs_evaluations, 1 + 4 * 7);
}

#[test]
fn rk45_global_error_falls_in_proportion_to_the_tolerance() {
    // Local extrapolation: the propagated fifth-order solution has local
    // error ~ h⁶ while h ~ tol^{1/5} is set by the fourth-order estimate, so
    // the global error ~ (T/h)·h⁶ ~ tol: slope 1 in log-log.
    let tols = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
    let t_end: f64 = 10.0;
    let mut errs = Vec::new();
    for &tol in &tols {
        let opts = Rk45Options::with_tol(Tolerances {
            rtol: tol,
            atol: tol.into(),
        });
        let mut st = Rk45::new(2, opts).unwrap();
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut oscillator(), &mut st, 0.0, &[1.0, 0.0], t_end)
            .unwrap();
        let e = (sol.y_final[0] - t_end.cos()).hypot(sol.y_final[1] + t_end.sin());
        errs.push(e);
    }
    for w in errs.windows(2) {
        assert!(w[1] < w[0], "error must fall with the tolerance: {errs:?}");
    }
    let slope = log_slope(&tols, &errs);
    eprintln!("rk45 errors {errs:?}, slope {slope}");
    // "Roughly proportional": step-size quantization makes single decades
    // noisy, the fitted slope over six decades must be within 0.2 of 1.
    assert!((slope - 1.0).abs() < 0.2, "slope {slope}, errors {errs:?}");
}

/// One Rk45 step of size h from y(0) = 1 on y' = -y; returns the largest
/// error of the dense output against e^{-t} over interior points.
fn dense_error_one_step(h: f64) -> f64 {
    let opts = Rk45Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 0.5,
                atol: 1.0.into(),
            },
            h_init: Some(h),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut st = Rk45::new(1, opts).unwrap();
    let mut sys = decay();
    let mut y = [1.0];
    let mut stats = Stats::default();
    st.init(&mut sys, 0.0, &y, h).unwrap();
    let t_new = st.step(&mut sys, 0.0, &mut y, h, &mut stats).unwrap();
    assert_eq!(t_new, h);
    assert_eq!(stats.rejected_steps, 0);
    let mut out = [0.0];
    // θ = 1 reproduces the step's end state.
    st.dense_output(h, &mut out).unwrap();
    assert!((out[0] - y[0]).abs() < 1e-15);
    (1..10)
        .map(|k| {
            let t = h * k as f64 / 10.0;
            st.dense_output(t, &mut out).unwrap();
            (out[0] - (-t).exp()).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn dopri5_interpolant_has_local_order_five() {
    // A fourth-order continuous extension has local error O(h⁵): halving h
    // divides it by ~32. Forming the dense coefficients after the FSAL swap
    // (k₁ replaced by k₇) would leave an O(h²) error and a slope near 2.
    let hs = [0.4, 0.2, 0.1, 0.05];
    let errs: Vec<f64> = hs.iter().map(|&h| dense_error_one_step(h)).collect();
    let slope = log_slope(&hs, &errs);
    eprintln!("dense errors {errs:?}, slope {slope}");
    assert!((slope - 5.0).abs() < 0.3, "slope {slope}, errors {errs:?}");
}

/// Explicit Euler, written against the public trait only: the user-stepper
/// path of the driver.
struct Euler {
    h: f64,
    f: Vec<f64>,
}

impl Stepper for Euler {
    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        _stats: &mut Stats,
    ) -> Result<f64, kane::ode::OdeError> {
        let r = t_end - t;
        let h = if r.abs() <= self.h * 1.000001 {
            r
        } else {
            self.h * r.signum()
        };
        sys.rhs(t, y, &mut self.f)?;
        for (yi, fi) in y.iter_mut().zip(&self.f) {
            *yi += h * fi;
        }
        Ok(if h == r { t_end } else { t + h })
    }
}

#[test]
fn user_stepper_runs_in_the_driver_with_statistics() {
    let hs = [0.01, 0.005, 0.0025];
    let mut errs = Vec::new();
    for &h in &hs {
        let mut st = Euler { h, f: vec![0.0] };
        let sol = Integrator::new()
            .run(&mut decay(), &mut st, 0.0, &[1.0], 1.0)
            .unwrap();
        let n = (1.0 / h).round() as usize;
        assert_eq!(sol.stats.accepted_steps, n);
        assert_eq!(sol.stats.rhs_evaluations, n);
        assert_eq!(sol.len(), n + 1);
        errs.push((sol.y_final[0] - (-1.0f64).exp()).abs());
    }
    // First order: the error halves with h (O(h) correction below 1 %).
    let slope = log_slope(&hs, &errs);
    eprintln!("euler errors {errs:?}, slope {slope}");
    assert!((slope - 1.0).abs() < 0.02, "slope {slope}");
}
