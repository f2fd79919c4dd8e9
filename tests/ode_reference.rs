//! Published reference problems: the Arenstorf orbit and the Kepler problem.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use kane::ode::{FnSystem, Integrator, Output, Rk45, Rk45Options, Tolerances};

/// Restricted three-body problem, Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// §II.0, eq. (0.1); state (y1, y2, y1', y2').
const MU: f64 = 0.012277471;
/// Period of the Arenstorf orbit (ibid.).
const T_ARENSTORF: f64 = 17.0652165601579625588917206249;
const Y0_ARENSTORF: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];

fn arenstorf(_t: f64, y: &[f64], d: &mut [f64]) {
    let mu1 = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
    let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
    d[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
}

fn rk45(dim: usize, tol: f64) -> Rk45 {
    let opts = Rk45Options::with_tol(Tolerances {
        rtol: tol,
        atol: tol.into(),
    });
    Rk45::new(dim, opts).unwrap()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn arenstorf_period(tol: f64, t0: f64, t_end: f64) -> kane::ode::Solution {
    let mut sys = FnSystem::new(4, arenstorf);
    let mut st = rk45(4, tol);
    Integrator::new()
        .output(Output::Final)
        .run(&mut sys, &mut st, t0, &Y0_ARENSTORF, t_end)
        .unwrap()
}

#[test]
fn arenstorf_orbit_closes_after_one_period() {
    let sol = arenstorf_period(1e-10, 0.0, T_ARENSTORF);
    let pos = dist(&sol.y_final[..2], &Y0_ARENSTORF[..2]);
    let full = dist(&sol.y_final, &Y0_ARENSTORF);
    eprintln!(
        "arenstorf 1e-10: position {pos:.3e}, state {full:.3e}, {:?}",
        sol.stats
    );
    // The published closure, ~1e-6, on the position (measured: 1.6e-8),
    // and 10x the measured value, which a loss of fifth-order accuracy
    // would exceed.
    assert!(pos < 1e-6, "position error {pos}");
    assert!(pos < 1.6e-7, "position error {pos} (measured 1.6e-8)");
    // The orbit closes 6.3e-3 from the moon, where |ÿ| = 315 against
    // |ẏ| = 2: a phase error δt costs 2δt in position but 315δt in velocity.
    // Budget: ~840 steps of local error <= 1e-10 each, i.e. ~1e-7 in
    // position without amplification, δt <= 6e-8, so a state error
    // <= 315 · 6e-8 ≈ 2e-5. (SciPy's RK45 at the same tolerances: 3.5e-6.)
    assert!(full < 2e-5, "state error {full}");
    assert_eq!(sol.t_final, T_ARENSTORF);
}

#[test]
fn arenstorf_orbit_closes_backwards_in_time() {
    // Periodic both ways: from y0 back to t = -T returns to y0, as forwards.
    let sol = arenstorf_period(1e-10, 0.0, -T_ARENSTORF);
    let pos = dist(&sol.y_final[..2], &Y0_ARENSTORF[..2]);
    assert!(pos < 1e-6, "position error {pos}");
    assert!(sol.stats.accepted_steps > 100);
}

/// Run with `--nocapture` (scripts/arenstorf_scipy.py does) to print the
/// numbers compared with SciPy's `solve_ivp(method="RK45")`.
#[test]
fn arenstorf_comparison_at_1e8() {
    let sol = arenstorf_period(1e-8, 0.0, T_ARENSTORF);
    let err = dist(&sol.y_final, &Y0_ARENSTORF);
    println!(
        "KANE nfev={} naccepted={} nrejected={} err={:.6e} pos_err={:.6e}",
        sol.stats.rhs_evaluations,
        sol.stats.accepted_steps,
        sol.stats.rejected_steps,
        err,
        dist(&sol.y_final[..2], &Y0_ARENSTORF[..2])
    );
    // FSAL: 6 evaluations per attempt, plus f(t0) and the initial-step probe.
    let attempts = sol.stats.accepted_steps + sol.stats.rejected_steps;
    assert_eq!(sol.stats.rhs_evaluations, 6 * attempts + 2);
    // Tolerance proportionality from the 1e-10 run (state error < 2e-5):
    // 100x the tolerance, 100x the error.
    assert!(err < 2e-3, "state error {err}");
}

/// Kepler problem, eccentricity e = 0.5, semi-major axis 1, GM = 1: start at
/// pericentre q = (1 - e, 0), p = (0, sqrt((1 + e)/(1 - e))). Energy
/// H = |p|²/2 - 1/|q| = -1/2, angular momentum L = sqrt(1 - e²), period 2π.
fn kepler(_t: f64, y: &[f64], d: &mut [f64]) {
    let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = -y[0] / r3;
    d[3] = -y[1] / r3;
}

#[test]
fn kepler_orbit_conserves_energy_and_angular_momentum_and_closes() {
    let e: f64 = 0.5;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let tol = 1e-10;
    let mut sys = FnSystem::new(4, kepler);
    let sol = Integrator::new()
        .run(
            &mut sys,
            &mut rk45(4, tol),
            0.0,
            &y0,
            2.0 * std::f64::consts::PI,
        )
        .unwrap();
    let n = sol.stats.accepted_steps as f64;
    // Each accepted step's local error is <= tol·(1 + |y|_max)·sqrt(4) in
    // the 2-norm (|y| <= sqrt(3) here); energy and momentum have gradients of
    // norm <= |p| + 1/|q|² <= 1.8 + 4 and |(p, q)| <= 2. Summed over the
    // steps that bounds their drift (the fifth-order solution's actual local
    // error is far below the estimate, so this is safe).
    let local = tol * (1.0 + 3f64.sqrt()) * 2.0;
    let bound_h = n * local * 5.8;
    let bound_l = n * local * 2.0;
    let (mut dh, mut dl) = (0.0f64, 0.0f64);
    for (_, y) in sol.iter() {
        let h = 0.5 * (y[2] * y[2] + y[3] * y[3]) - 1.0 / y[0].hypot(y[1]);
        let l = y[0] * y[3] - y[1] * y[2];
        dh = dh.max((h + 0.5).abs());
        dl = dl.max((l - (1.0 - e * e).sqrt()).abs());
    }
    let close = dist(&sol.y_final, &y0);
    eprintln!(
        "kepler: {} steps, dH {dh:.2e} (<{bound_h:.2e}), dL {dl:.2e} (<{bound_l:.2e}), closure {close:.2e}",
        n
    );
    assert!(dh < bound_h, "energy drift {dh}");
    assert!(dl < bound_l, "angular momentum drift {dl}");
    // The a-priori bounds above would also hold for a stepper that
    // propagated the fourth-order solution (whose local error is the
    // estimate itself, ~tol per step). The fifth-order solution's is far
    // smaller: measured dH 2.2e-10, dL 1.7e-10 over 181 steps; 10x that
    // guards the local extrapolation.
    assert!(dh < 2.2e-9, "energy drift {dh} (measured 2.2e-10)");
    assert!(
        dl < 1.7e-9,
        "angular momentum drift {dl} (measured 1.7e-10)"
    );
    // Closure: an energy error δH changes the period by δT = 3π δH (Kepler's
    // third law, T = 2π (-2H)^{-3/2}), which at pericentre (|ẏ| <= 4, |ÿ| = 4)
    // costs <= 4·δT in the state, on top of the local errors themselves.
    let bound_close = 4.0 * 3.0 * std::f64::consts::PI * bound_h + n * local;
    assert!(
        close < bound_close,
        "closure error {close} (bound {bound_close})"
    );
}
