//! DOP853 (Hairer's 8(5,3) pair): SciPy's steps on the Arenstorf orbit,
//! the orbit's closure, order 8, a dense output of order 7, events.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use kane::ode::{
    Dop853, Dop853Options, Dopri5, Dopri5Options, Event, FnSystem, Integrator, OdeError, Output,
    PiController, Stats, StepOptions, Stepper, Tolerances,
};

/// Restricted three-body problem, Hairer, Nørsett & Wanner, *Solving ODEs I*,
/// §II.0, eq. (0.1); state (y1, y2, y1', y2').
const MU: f64 = 0.012277471;
/// Period of the Arenstorf orbit (ibid.): y(T) = y(0).
const T: f64 = 17.0652165601579625588917206249;
const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];

fn arenstorf(_t: f64, y: &[f64], d: &mut [f64]) {
    let mu1 = 1.0 - MU;
    let d1 = ((y[0] + MU).powi(2) + y[1] * y[1]).powf(1.5);
    let d2 = ((y[0] - mu1).powi(2) + y[1] * y[1]).powf(1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + MU) / d1 - MU * (y[0] - mu1) / d2;
    d[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - MU * y[1] / d2;
}

fn tol(t: f64) -> Tolerances {
    Tolerances {
        rtol: t,
        atol: t.into(),
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// One SciPy run of tests/data/arenstorf_dop853_scipy.json (written by
/// scripts/arenstorf_dop853_scipy.py).
struct ScipyRun {
    tol: f64,
    accepted_steps: usize,
    nfev: usize,
    y_final: Vec<f64>,
    dense_t: Vec<f64>,
    dense_y: Vec<f64>,
}

fn numbers_after(s: &str, key: &str) -> Vec<f64> {
    let rest = &s[s.find(key).unwrap() + key.len()..];
    let open = rest.find('[').unwrap();
    // The list ends where the brackets balance again.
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

fn scipy_runs() -> Vec<ScipyRun> {
    let text = include_str!("data/arenstorf_dop853_scipy.json");
    text.split("\"tol\"")
        .skip(1)
        .map(|chunk| {
            let chunk = format!("\"tol\"{chunk}");
            ScipyRun {
                tol: field(&chunk, "\"tol\""),
                accepted_steps: field(&chunk, "\"accepted_steps\"") as usize,
                nfev: field(&chunk, "\"nfev\"") as usize,
                y_final: numbers_after(&chunk, "\"y_final\""),
                dense_t: numbers_after(&chunk, "\"dense_t\""),
                dense_y: numbers_after(&chunk, "\"dense_y\""),
            }
        })
        .collect()
}

/// |y(T) − ỹ(T)| for ỹ(0) = y0 with one ulp added to its last component,
/// with SciPy's settings at `tol`: how much the orbit amplifies round-off.
fn ulp_sensitivity(t: f64) -> f64 {
    let run = |y0: &[f64]| {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st = Dop853::new(4, Dop853Options::scipy(tol(t))).unwrap();
        Integrator::new()
            .output(Output::Final)
            .run(&mut sys, &mut st, 0.0, y0, T)
            .unwrap()
            .y_final
    };
    let mut nudged = Y0;
    nudged[3] = f64::from_bits(nudged[3].to_bits() + 1);
    dist(&run(&Y0), &run(&nudged))
}

#[test]
fn arenstorf_takes_scipys_steps_at_four_tolerances() {
    let runs = scipy_runs();
    assert_eq!(runs.len(), 4);
    for run in &runs {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st = Dop853::new(4, Dop853Options::scipy(tol(run.tol))).unwrap();
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut sys, &mut st, 0.0, &Y0, T)
            .unwrap();
        eprintln!(
            "tol {:e}: kane {} steps / {} evaluations, SciPy {} / {}",
            run.tol,
            sol.stats.accepted_steps,
            sol.stats.rhs_evaluations,
            run.accepted_steps,
            run.nfev
        );
        // Same method, same controller, same initial step, same landing: the
        // same steps (round-off in the last bits does not move a decision
        // on this problem).
        assert_eq!(
            sol.stats.accepted_steps, run.accepted_steps,
            "tol {}",
            run.tol
        );
        assert_eq!(sol.stats.rhs_evaluations, run.nfev, "tol {}", run.tol);
        // The two runs take the same steps and differ only by round-off (the
        // order of the sums, `powf` against `**`), which the orbit's close
        // lunar passages amplify. Measure that amplification: the effect of
        // one ulp in y0 on the same run. kane and SciPy must agree within
        // 50 such ulps (measured: 1.6 to 5.6 of them at the four tolerances).
        let sens = ulp_sensitivity(run.tol);
        let d = dist(&sol.y_final, &run.y_final);
        eprintln!("  |kane − SciPy| = {d:.3e}, effect of one ulp in y0 {sens:.3e}");
        assert!(d < 50.0 * sens, "tol {}: |kane − SciPy| = {d:e}", run.tol);
    }
}

#[test]
fn arenstorf_dense_output_matches_scipys() {
    for run in scipy_runs() {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st = Dop853::new(4, Dop853Options::scipy(tol(run.tol))).unwrap();
        let sol = Integrator::new()
            .output(Output::Times(run.dense_t.clone()))
            .run(&mut sys, &mut st, 0.0, &Y0, T)
            .unwrap();
        // Output times do not change the steps; the three extra stages are
        // the dense output's cost on each step with an output time strictly
        // inside it (the others skip them, as SciPy's solve_ivp does).
        assert_eq!(sol.stats.accepted_steps, run.accepted_steps);
        let mut st = Dop853::new(4, Dop853Options::scipy(tol(run.tol))).unwrap();
        let steps = Integrator::new()
            .output(Output::Steps)
            .run(&mut sys, &mut st, 0.0, &Y0, T)
            .unwrap();
        let with_output = steps
            .t
            .windows(2)
            .filter(|w| run.dense_t.iter().any(|&t| w[0] < t && t < w[1]))
            .count();
        assert!(
            0 < with_output && with_output < run.accepted_steps,
            "{with_output}"
        );
        assert_eq!(
            sol.stats.rhs_evaluations,
            run.nfev + 3 * with_output,
            "tol {}",
            run.tol
        );
        // As for the final state: round-off apart, the same interpolants.
        let sens = ulp_sensitivity(run.tol);
        for (i, (_, y)) in sol.iter().enumerate() {
            let d = dist(y, &run.dense_y[4 * i..4 * i + 4]);
            assert!(
                d < 50.0 * sens,
                "tol {}, t = {}: {d:e}",
                run.tol,
                run.dense_t[i]
            );
        }
    }
}

#[test]
fn arenstorf_orbit_closes_with_the_tolerance() {
    // Published fact: the orbit is periodic with period T, so y(T) = y0.
    // With the default (Hairer) controller the closure error falls with the
    // tolerance; at 1e-12 it is below 1e-8 (SciPy: 1.6e-9 at 1e-12).
    let mut last = f64::INFINITY;
    for t in [1e-6, 1e-8, 1e-10, 1e-12] {
        let mut sys = FnSystem::new(4, arenstorf);
        let sol = Integrator::new()
            .output(Output::Final)
            .run(
                &mut sys,
                &mut Dop853::new(4, Dop853Options::with_tol(tol(t))).unwrap(),
                0.0,
                &Y0,
                T,
            )
            .unwrap();
        let e = dist(&sol.y_final, &Y0);
        eprintln!("dop853 tol {t:e}: closure {e:.3e}, {:?}", sol.stats);
        assert!(e < last, "tol {t}: {e} not below {last}");
        last = e;
    }
    assert!(last < 1e-8, "{last}");
}

#[test]
fn fewer_evaluations_than_dopri5_at_tight_tolerance() {
    let run = |dop853: bool| {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st: Box<dyn Stepper> = if dop853 {
            Box::new(Dop853::new(4, Dop853Options::scipy(tol(1e-12))).unwrap())
        } else {
            Box::new(Dopri5::new(4, Dopri5Options::with_tol(tol(1e-12))).unwrap())
        };
        Integrator::new()
            .output(Output::Final)
            .run(&mut sys, &mut st, 0.0, &Y0, T)
            .unwrap()
    };
    let (hi, lo) = (run(true), run(false));
    eprintln!(
        "rtol = atol = 1e-12: Dop853 {} evaluations (closure {:.2e}), Dopri5 {} ({:.2e})",
        hi.stats.rhs_evaluations,
        dist(&hi.y_final, &Y0),
        lo.stats.rhs_evaluations,
        dist(&lo.y_final, &Y0)
    );
    // Measured: 4286 against 12692 evaluations, and a 20 times smaller
    // closure error.
    assert!(2 * hi.stats.rhs_evaluations < lo.stats.rhs_evaluations);
    assert!(dist(&hi.y_final, &Y0) < dist(&lo.y_final, &Y0));
}

/// y' = y cos t, y(0) = 1: y = exp(sin t).
fn smooth() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |t: f64, y: &[f64], d: &mut [f64]| d[0] = y[0] * t.cos())
}

/// Options that make Dop853 take fixed steps of size h: tolerances loose
/// enough that every step is accepted, the step capped at h.
fn fixed(h: f64) -> Dop853Options {
    Dop853Options {
        step: StepOptions {
            tol: Tolerances {
                rtol: 0.5,
                atol: 1e3.into(),
            },
            h_init: Some(h),
            h_max: h,
            ..Default::default()
        },
        ..Default::default()
    }
}

fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let num: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let den: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    num / den
}

#[test]
fn global_error_is_of_order_eight() {
    // The harmonic oscillator over [0, 16] with fixed steps: halving h
    // divides the error by 2^8 = 256 (measured ratios 258 to 265). The
    // nonlinear order conditions are checked on the tableau itself
    // (tests/ode_tableau.rs).
    let hs = [1.0, 0.5, 0.25, 0.125];
    let mut errs = Vec::new();
    for &h in &hs {
        let mut osc = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1];
            d[1] = -y[0];
        });
        let sol = Integrator::new()
            .output(Output::Final)
            .run(
                &mut osc,
                &mut Dop853::new(2, fixed(h)).unwrap(),
                0.0,
                &[1.0, 0.0],
                16.0,
            )
            .unwrap();
        assert_eq!(sol.stats.accepted_steps, (16.0 / h) as usize);
        assert_eq!(sol.stats.rejected_steps, 0);
        errs.push((sol.y_final[0] - 16f64.cos()).hypot(sol.y_final[1] + 16f64.sin()));
    }
    let slope = log_slope(&hs, &errs);
    eprintln!("dop853 fixed-step errors {errs:?}, slope {slope}");
    assert!((slope - 8.0).abs() < 0.15, "slope {slope}, errors {errs:?}");
}

#[test]
fn dense_output_is_of_order_seven() {
    // An order-7 continuous extension has local error O(h^8) inside one step.
    let hs = [0.8, 0.4, 0.2, 0.1];
    let mut errs = Vec::new();
    for &h in &hs {
        let mut st = Dop853::new(1, fixed(h)).unwrap();
        let mut sys = smooth();
        let mut y = [1.0];
        let mut stats = Stats::default();
        st.init(&mut sys, 0.0, &y, h).unwrap();
        assert_eq!(st.step(&mut sys, 0.0, &mut y, h, &mut stats).unwrap(), h);
        let mut out = [0.0];
        st.dense_output(h, &mut out).unwrap();
        assert!((out[0] - y[0]).abs() < 1e-15, "θ = 1 is the step's end");
        // The interpolant's error against the exact solution, less the
        // step's own (order-9) local error at its end, which is far smaller.
        let e = (1..10)
            .map(|k| {
                let t = h * k as f64 / 10.0;
                st.dense_output(t, &mut out).unwrap();
                (out[0] - t.sin().exp()).abs()
            })
            .fold(0.0, f64::max);
        errs.push(e);
    }
    let slope = log_slope(&hs, &errs);
    eprintln!("dop853 dense errors {errs:?}, slope {slope}");
    assert!((slope - 8.0).abs() < 0.5, "slope {slope}, errors {errs:?}");
}

#[test]
fn events_and_hooks_work_as_with_dopri5() {
    // y1 = 0 crossings of the orbit: located on the 7th-order dense output,
    // they agree with Dopri5's at tight tolerance.
    let roots = |dop853: bool| {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st: Box<dyn Stepper> = if dop853 {
            Box::new(Dop853::new(4, Dop853Options::with_tol(tol(1e-11))).unwrap())
        } else {
            Box::new(
                Dopri5::new(
                    4,
                    Dopri5Options {
                        step: StepOptions {
                            tol: tol(1e-11),
                            ..Default::default()
                        },
                        controller: PiController::default(),
                        ..Default::default()
                    },
                )
                .unwrap(),
            )
        };
        let sol = Integrator::new()
            .output(Output::Final)
            .event(Event::new(|_t, y| y[1]))
            .run(&mut sys, &mut st, 0.0, &Y0, T)
            .unwrap();
        sol.events.iter().map(|e| e.t).collect::<Vec<_>>()
    };
    let (a, b) = (roots(true), roots(false));
    assert!(a.len() >= 2, "{a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-7, "{a:?} vs {b:?}");
    }
}

/// A deferred dense output (the driver's way) gives the same values, bit for
/// bit, as one formed on every step; a stepper asked to defer refuses a
/// step it was not prepared for instead of answering with the previous
/// step's polynomial.
#[test]
fn deferred_dense_output_is_the_eager_one_and_never_stale() {
    let times: Vec<f64> = (1..40).map(|k| k as f64 * T / 40.0).collect();
    let run = |keep: bool| {
        let mut sys = FnSystem::new(4, arenstorf);
        let mut st = Dop853::new(4, Dop853Options::scipy(tol(1e-9))).unwrap();
        let mut integrator = Integrator::new().output(Output::Times(times.clone()));
        if keep {
            // A kept dense output needs every step's polynomial.
            integrator = integrator.keep_dense_output();
        }
        integrator.run(&mut sys, &mut st, 0.0, &Y0, T).unwrap()
    };
    let (lazy, every) = (run(false), run(true));
    assert_eq!(lazy.t, every.t);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&lazy.y), bits(&every.y));
    let steps = lazy.stats.accepted_steps;
    assert_eq!(steps, every.stats.accepted_steps);
    // 39 output times fall in at most 39 of the steps: the others saved
    // their three evaluations.
    assert!(steps > 39, "{steps}");
    let saved = every.stats.rhs_evaluations - lazy.stats.rhs_evaluations;
    assert!(saved >= 3 * (steps - 39), "{saved} for {steps} steps");

    // Direct use: deferral is opt-in, and an unprepared step is refused.
    let mut sys = FnSystem::new(4, arenstorf);
    let mut eager = Dop853::new(4, Dop853Options::scipy(tol(1e-9))).unwrap();
    let mut lazy = eager.clone();
    assert!(lazy.defer_dense_output());
    let mut stats = Stats::default();
    let (mut y1, mut y2) = (Y0, Y0);
    let t1 = eager.step(&mut sys, 0.0, &mut y1, T, &mut stats).unwrap();
    let t2 = lazy.step(&mut sys, 0.0, &mut y2, T, &mut stats).unwrap();
    assert_eq!((t1, bits(&y1)), (t2, bits(&y2)));
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    assert_eq!(
        lazy.dense_output(0.5 * t2, &mut b),
        Err(OdeError::DenseOutputUnavailable)
    );
    assert!(lazy.interpolant().is_none());
    lazy.prepare_dense_output(&mut sys).unwrap();
    eager.dense_output(0.5 * t1, &mut a).unwrap();
    lazy.dense_output(0.5 * t2, &mut b).unwrap();
    assert_eq!(bits(&a), bits(&b));
    // The next step drops the previous step's polynomial until prepared.
    let t3 = lazy.step(&mut sys, t2, &mut y2, T, &mut stats).unwrap();
    assert_eq!(
        lazy.dense_output(0.5 * (t2 + t3), &mut b),
        Err(OdeError::DenseOutputUnavailable)
    );
}
