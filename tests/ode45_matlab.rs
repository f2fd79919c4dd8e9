//! The MATLAB `ode45` profile (`Ode45`, `Output::Refine(4)`) against an
//! independent implementation of /shared/ODE45.md in Python
//! (scripts/ode45_reference.py, data in tests/data/ode45_reference.json):
//! the same steps, the same step sizes and the same output rows.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use kane::ode::{
    FnSystem, Integrator, Ode45, Ode45Options, OdeError, OdeSystem, Output, Tolerances,
};

const MU: f64 = 0.012277471;

fn arenstorf(_t: f64, y: &[f64], d: &mut [f64]) {
    let mu1 = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
    let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
    d[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
}

fn van_der_pol(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = y[1];
    d[1] = (1.0 - y[0] * y[0]) * y[1] - y[0];
}

struct Case {
    name: String,
    t0: f64,
    tf: f64,
    y0: Vec<f64>,
    rtol: f64,
    atol: f64,
    accepted: usize,
    rejected: usize,
    nfev: usize,
    steps: Vec<f64>,
    t: Vec<f64>,
    y: Vec<f64>,
}

fn list_after(s: &str, key: &str) -> Vec<f64> {
    let rest = &s[s.find(key).unwrap() + key.len()..];
    let open = rest.find('[').unwrap();
    let mut depth = 0;
    let mut end = open;
    for (i, ch) in rest[open..].char_indices() {
        match ch {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    end = open + i;
                    break;
                }
            }
            _ => {}
        }
    }
    rest[open..end]
        .split(|c: char| c == ',' || c == '[' || c == ']' || c.is_whitespace())
        .filter(|v| !v.is_empty())
        .map(|v| v.parse().unwrap())
        .collect()
}

fn field(s: &str, key: &str) -> f64 {
    let rest = &s[s.find(key).unwrap() + key.len()..];
    let rest = rest.trim_start_matches([':', ' ']);
    rest.split([',', '}'])
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

fn cases() -> Vec<Case> {
    let text = include_str!("data/ode45_reference.json");
    text.split("{\"name\"")
        .skip(1)
        .map(|c| Case {
            name: c.split('"').nth(1).unwrap().to_string(),
            t0: field(c, "\"t0\""),
            tf: field(c, "\"tf\""),
            y0: list_after(c, "\"y0\""),
            rtol: field(c, "\"rtol\""),
            atol: field(c, "\"atol\""),
            accepted: field(c, "\"accepted_steps\"") as usize,
            rejected: field(c, "\"rejected_steps\"") as usize,
            nfev: field(c, "\"nfev\"") as usize,
            steps: list_after(c, "\"steps\""),
            t: list_after(c, "\"t\""),
            y: list_after(c, "\"y\""),
        })
        .collect()
}

fn system(name: &str) -> Box<dyn OdeSystem> {
    if name.starts_with("arenstorf") {
        Box::new(FnSystem::new(4, arenstorf))
    } else {
        Box::new(FnSystem::new(2, van_der_pol))
    }
}

#[test]
fn ode45_takes_the_steps_of_the_reference_implementation() {
    let cases = cases();
    assert_eq!(cases.len(), 3);
    for c in &cases {
        let mut sys = system(&c.name);
        let n = c.y0.len();
        let opts = Ode45Options {
            tol: Tolerances {
                rtol: c.rtol,
                atol: c.atol.into(),
            },
            ..Default::default()
        };
        let mut st = Ode45::new(n, opts.clone()).unwrap();
        let sol = Integrator::new()
            .output(Output::Refine(4))
            .run(&mut *sys, &mut st, c.t0, &c.y0, c.tf)
            .unwrap();
        assert_eq!(sol.stats.accepted_steps, c.accepted, "{}", c.name);
        assert_eq!(sol.stats.rejected_steps, c.rejected, "{}", c.name);
        assert_eq!(sol.stats.rhs_evaluations, c.nfev, "{}", c.name);
        // MATLAB's Refine = 4: 4 S + 1 rows.
        assert_eq!(sol.len(), 4 * c.accepted + 1, "{}", c.name);
        assert_eq!(sol.t.len(), c.t.len());
        // Step sizes: the step ends are every fourth row. Both compute the
        // same arithmetic in a different order (numpy's dot products), so
        // they agree to round-off: 1e-12 relative to the span.
        let span = (c.tf - c.t0).abs();
        let mut worst_t = 0.0f64;
        for (k, h_ref) in c.steps.iter().enumerate() {
            let h = sol.t[4 * (k + 1)] - sol.t[4 * k];
            worst_t = worst_t.max((h - h_ref).abs() / span);
        }
        for (t, t_ref) in sol.t.iter().zip(&c.t) {
            worst_t = worst_t.max((t - t_ref).abs() / span);
        }
        let mut worst_y = 0.0f64;
        for (y, y_ref) in sol.y.iter().zip(&c.y) {
            worst_y = worst_y.max((y - y_ref).abs() / y_ref.abs().max(1.0));
        }
        eprintln!(
            "{}: {} steps, {} rejected, {} evaluations; worst |Δt|/span {worst_t:.1e}, worst |Δy| {worst_y:.1e}",
            c.name, c.accepted, c.rejected, c.nfev
        );
        // Round-off only: the step counts and every accept/reject decision
        // agree exactly. Along the Arenstorf orbit the close lunar passages
        // amplify round-off (one ulp in y0 moves y(T) by 3e-11 to 5e-10,
        // tests/ode_dop853.rs), and 557 steps of a few ulps each reach 1e-9;
        // van der Pol does not amplify it.
        let (bound_t, bound_y) = if c.name == "arenstorf" {
            (1e-9, 1e-7)
        } else {
            // The error estimate is a difference of nearly equal stage sums:
            // its round-off is relative to y, not to itself, and moves each
            // step size by ~1e-12 relative.
            (1e-11, 1e-10)
        };
        assert!(worst_t < bound_t, "{}: {worst_t:e}", c.name);
        assert!(worst_y < bound_y, "{}: {worst_y:e}", c.name);
        assert_eq!(*sol.t.last().unwrap(), c.tf, "lands on t_end exactly");
    }
}

#[test]
fn ode45_defaults_and_refused_options() {
    // MaxStep defaults to a tenth of the span: no step longer than that.
    let mut sys = FnSystem::new(1, |_t: f64, _y: &[f64], d: &mut [f64]| d[0] = 1.0);
    let mut st = Ode45::new(1, Ode45Options::default()).unwrap();
    let sol = Integrator::new()
        .run(&mut sys, &mut st, 0.0, &[0.0], 10.0)
        .unwrap();
    // y' = 1 has zero error: from MATLAB's initial step 1/rh (rh = 1 /
    // threshold / (0.8 rtol^{1/5}), threshold = atol/rtol = 1e-3) each step
    // is 5 times the last until MaxStep = 1 caps it; the last lands on 10.
    let h: Vec<f64> = sol.t.windows(2).map(|w| w[1] - w[0]).collect();
    let rh = 1.0 / 1e-3 / (0.8 * 1e-3f64.powf(0.2));
    assert!((h[0] - 1.0 / rh).abs() < 1e-15, "{h:?}");
    let capped = h.iter().position(|&x| x > 0.999).unwrap();
    for k in 1..capped {
        assert!((h[k] - 5.0 * h[k - 1]).abs() < 1e-12 * h[k], "{h:?}");
    }
    assert!(h.iter().all(|&x| x <= 1.0 + 1e-12), "{h:?}");
    assert!(
        h[capped..h.len() - 1]
            .iter()
            .all(|&x| (x - 1.0).abs() < 1e-12),
        "{h:?}"
    );
    assert_eq!(*sol.t.last().unwrap(), 10.0);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = Ode45::new(
            1,
            Ode45Options {
                max_step: Some(bad),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(
            matches!(err, OdeError::InvalidStepSize { name: "h_max", .. }),
            "{err:?}"
        );
    }
    assert!(matches!(
        Integrator::new()
            .output(Output::Refine(0))
            .run(&mut sys, &mut st, 0.0, &[0.0], 1.0)
            .unwrap_err(),
        OdeError::InvalidStepSize { name: "refine", .. }
    ));
    // A NaN stage is an error at once (MATLAB would integrate through it).
    let mut nan = FnSystem::new(1, |t: f64, _y: &[f64], d: &mut [f64]| {
        d[0] = if t > 0.5 { f64::NAN } else { 1.0 };
    });
    let err = Integrator::new()
        .run(
            &mut nan,
            &mut Ode45::new(1, Ode45Options::default()).unwrap(),
            0.0,
            &[0.0],
            1.0,
        )
        .unwrap_err();
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { .. }),
        "{err:?}"
    );
}
