//! Radau5 with the finite-difference Jacobian a system without its own gets
//! (the default of `OdeSystem::jacobian`: Salane's adaptive differences, as
//! SciPy's `num_jac`) against SciPy's `Radau` with `num_jac`, on Robertson's
//! kinetics, Van der Pol (μ = 1000), HIRES and the Oregonator at rtol 1e-4
//! to 1e-10 (issue 20, point 11): Jacobians, LU decompositions and
//! evaluations within 1.2x SciPy's, the error at t_end against a tight
//! reference within the tolerance, and the errors no worse than SciPy's
//! over round-off (both over the same 32 first steps, compared by rank).
//! Reference data: tests/data/radau_fd_scipy.json, written by
//! scripts/radau_fd_scipy.py (the error measure is defined there), and
//! tests/data/radau_fd_ensemble_scipy.json, by
//! scripts/radau_fd_ensemble_scipy.py.

use kane::ode::{
    FnSystem, Integrator, NewtonConvergence, OdeError, Output, Radau5, Radau5Options, Stats,
    Tolerances,
};

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/radau_fd_scipy.json")).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn robertson(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    d[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
    d[2] = 3e7 * y[1] * y[1];
}

fn van_der_pol(_t: f64, y: &[f64], d: &mut [f64]) {
    const MU: f64 = 1000.0;
    d[0] = y[1];
    d[1] = MU * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
}

fn hires(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
    d[1] = 1.71 * y[0] - 8.75 * y[1];
    d[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
    d[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
    d[4] = -1.745 * y[4] + 0.43 * y[5] + 0.43 * y[6];
    d[5] = -280.0 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
    d[6] = 280.0 * y[5] * y[7] - 1.81 * y[6];
    d[7] = -280.0 * y[5] * y[7] + 1.81 * y[6];
}

fn oregonator(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = 77.27 * (y[1] + y[0] * (1.0 - 8.375e-6 * y[0] - y[1]));
    d[1] = (y[2] - (1.0 + y[0]) * y[1]) / 77.27;
    d[2] = 0.161 * (y[0] - y[2]);
}

/// A right-hand side f(t, y) written into its third argument.
type Rhs = fn(f64, &[f64], &mut [f64]);

/// The four problems of SciPy's comparison, by their names in the data.
const PROBLEMS: [(&str, Rhs); 4] = [
    ("robertson", robertson),
    ("van_der_pol", van_der_pol),
    ("hires", hires),
    ("oregonator", oregonator),
];

/// One run of kane's Radau5 with the default options: its statistics and
/// its error in the script's measure.
fn run(
    f: fn(f64, &[f64], &mut [f64]),
    problem: &serde_json::Value,
    rtol: f64,
    atol: f64,
) -> Result<(Stats, f64), OdeError> {
    run_from(f, problem, rtol, atol, NewtonConvergence::default(), None)
}

/// One run with the default Jacobian, the Newton test `newton` and, if
/// given, the first step `h_init` (else the stepper's own choice, SciPy's
/// rule): its statistics and its error in the script's measure.
fn run_from(
    f: fn(f64, &[f64], &mut [f64]),
    problem: &serde_json::Value,
    rtol: f64,
    atol: f64,
    newton: NewtonConvergence,
    h_init: Option<f64>,
) -> Result<(Stats, f64), OdeError> {
    let y0 = floats(&problem["y0"]);
    let y_ref = floats(&problem["y_ref"]);
    let t_end = problem["t_end"].as_f64().unwrap();
    let n = y0.len();
    let mut options = Radau5Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    })
    .with_newton_convergence(newton);
    options.step.h_init = h_init;
    let mut stepper = Radau5::new(n, options)?;
    let sol = Integrator::new().output(Output::Final).run(
        &mut FnSystem::new(n, f),
        &mut stepper,
        0.0,
        &y0,
        t_end,
    )?;
    let err = sol
        .y_final
        .iter()
        .zip(&y_ref)
        .map(|(y, r)| (y - r).abs() / (atol + rtol * r.abs()))
        // A NaN component makes the error NaN (`f64::max` would drop it).
        .fold(0.0, |m: f64, e| {
            if m.is_nan() || e.is_nan() {
                f64::NAN
            } else {
                m.max(e)
            }
        });
    Ok((sol.stats, err))
}

/// Runs `name` at every rtol of the data and compares with SciPy's work
/// (evaluations, Jacobians and LU decompositions within 1.2x SciPy's, the
/// error at t_end below 1, within the tolerance asked for): the comparisons
/// that fail.
fn check(name: &str, f: fn(f64, &[f64], &mut [f64])) -> Vec<String> {
    let data = reference();
    let problem = &data[name];
    let mut failures = Vec::new();
    eprintln!(
        "{name}: rtol  steps (SciPy)  nfev (SciPy)  njev (SciPy)  nlu (SciPy)  error (SciPy)"
    );
    for r in problem["runs"].as_array().unwrap() {
        let get = |k: &str| r[k].as_f64().unwrap();
        let (rtol, atol) = (get("rtol"), get("atol"));
        let (s, err) = run(f, problem, rtol, atol).unwrap();
        eprintln!(
            "{name}: {rtol:.0e}  {} ({})  {} ({})  {} ({})  {} ({})  {err:.3e} ({:.3e})",
            s.accepted_steps,
            get("steps"),
            s.rhs_evaluations,
            get("nfev"),
            s.jacobian_evaluations,
            get("njev"),
            s.lu_decompositions,
            get("nlu"),
            get("error"),
        );
        for (what, ours, scipy) in [
            ("evaluations", s.rhs_evaluations, get("nfev")),
            ("Jacobians", s.jacobian_evaluations, get("njev")),
            ("LU decompositions", s.lu_decompositions, get("nlu")),
        ] {
            if ours as f64 > 1.2 * scipy {
                failures.push(format!("rtol {rtol:e}: {ours} {what}, SciPy {scipy}"));
            }
        }
        if err.is_nan() || err >= 1.0 {
            failures.push(format!(
                "rtol {rtol:e}: error {err:.3e} above the tolerance"
            ));
        }
    }
    failures
}

fn assert_work(name: &str, f: fn(f64, &[f64], &mut [f64])) {
    let failures = check(name, f);
    assert!(failures.is_empty(), "{name}: {failures:#?}");
}

#[test]
fn robertson_work_within_1_2x_scipy_num_jac() {
    assert_work("robertson", robertson);
}

#[test]
fn van_der_pol_work_within_1_2x_scipy_num_jac() {
    assert_work("van_der_pol", van_der_pol);
}

#[test]
fn hires_work_within_1_2x_scipy_num_jac() {
    assert_work("hires", hires);
}

#[test]
fn oregonator_work_within_1_2x_scipy_num_jac() {
    assert_work("oregonator", oregonator);
}

/// On the two problems that do not amplify round-off into the step
/// sequence, kane's Radau5 takes SciPy's steps: the same accepted steps,
/// evaluations, Jacobians and LU decompositions at every rtol (the same controller,
/// Newton rule and Jacobian rule, and the last step, cut to land on t_end,
/// keeps the factors of the longer step as SciPy's does).
#[test]
fn van_der_pol_and_hires_take_scipys_steps() {
    let data = reference();
    let mut failures = Vec::new();
    for (name, f) in [
        ("van_der_pol", van_der_pol as fn(f64, &[f64], &mut [f64])),
        ("hires", hires),
    ] {
        let problem = &data[name];
        for r in problem["runs"].as_array().unwrap() {
            let get = |k: &str| r[k].as_f64().unwrap();
            let (s, _) = run(f, problem, get("rtol"), get("atol")).unwrap();
            for (what, ours, scipy) in [
                ("steps", s.accepted_steps, get("steps")),
                ("evaluations", s.rhs_evaluations, get("nfev")),
                ("Jacobians", s.jacobian_evaluations, get("njev")),
                ("LU decompositions", s.lu_decompositions, get("nlu")),
            ] {
                if ours as f64 != scipy {
                    failures.push(format!(
                        "{name} rtol {}: {ours} {what}, SciPy {scipy}",
                        get("rtol")
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// With a step bound that keeps moving the step (Van der Pol, μ = 1000,
/// `h_max` 0.005 to 0.02), Radau5 takes SciPy's steps too: a step the
/// bound moves starts without predictive memory and with new LU factors,
/// as in SciPy (tests/data/radau_max_step_scipy.json, written by
/// scripts/radau_max_step_scipy.py).
#[test]
fn a_bounded_step_follows_scipys_rule() {
    let data: serde_json::Value =
        serde_json::from_str(include_str!("data/radau_max_step_scipy.json")).unwrap();
    let y0 = floats(&data["y0"]);
    let t_end = data["t_end"].as_f64().unwrap();
    let mut failures = Vec::new();
    for r in data["runs"].as_array().unwrap() {
        let get = |k: &str| r[k].as_f64().unwrap();
        let mut opts = Radau5Options::with_tol(Tolerances {
            rtol: get("rtol"),
            atol: get("atol").into(),
        });
        opts.step.h_max = get("max_step");
        let mut stepper = Radau5::new(2, opts).unwrap();
        let sol = Integrator::new()
            .output(Output::Final)
            .run(
                &mut FnSystem::new(2, van_der_pol),
                &mut stepper,
                0.0,
                &y0,
                t_end,
            )
            .unwrap();
        let s = sol.stats;
        for (what, ours, scipy) in [
            ("steps", s.accepted_steps, get("steps")),
            ("LU decompositions", s.lu_decompositions, get("nlu")),
            ("Jacobians", s.jacobian_evaluations, get("njev")),
        ] {
            if ours as f64 != scipy {
                failures.push(format!(
                    "h_max {}: {ours} {what}, SciPy {scipy}",
                    get("max_step")
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// `P(a > b)` for `a` drawn from `ours` and `b` from `theirs` (ties count
/// a half): the Mann–Whitney statistic U / (n m), 1/2 when neither sample
/// tends to be the larger.
fn probability_larger(ours: &[f64], theirs: &[f64]) -> f64 {
    let u: f64 = ours
        .iter()
        .flat_map(|a| theirs.iter().map(move |b| (a, b)))
        .map(|(a, b)| match a.total_cmp(b) {
            std::cmp::Ordering::Greater => 1.0,
            std::cmp::Ordering::Equal => 0.5,
            std::cmp::Ordering::Less => 0.0,
        })
        .sum();
    u / (ours.len() * theirs.len()) as f64
}

/// The standard score of [`probability_larger`] under the hypothesis that
/// both samples come from one distribution: (P − 1/2) / √((n + m + 1) / (12 n m)).
fn rank_score(p: f64, n: usize, m: usize) -> f64 {
    let (n, m) = (n as f64, m as f64);
    (p - 0.5) / ((n + m + 1.0) / (12.0 * n * m)).sqrt()
}

fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    0.5 * (v[(n - 1) / 2] + v[n / 2])
}

/// The one-sided 5 % point of the largest of 28 standard scores (Bonferroni:
/// Φ⁻¹(1 − 0.05/28)).
const FAMILY_WISE_5_PERCENT_OF_28: f64 = 2.91;

/// The error target, "errors no worse than SciPy's", over
/// round-off. One SciPy run is no yardstick on Robertson and the
/// Oregonator: a change of 1e-13 in its first step moves its error at t_end
/// by up to 40x (Robertson rtol 1e-7: 3.6e-7 to 1.4e-5), as two
/// implementations of the same method differ. (The data also give each
/// run's reference resolution, printed here: where two errors differ by
/// less, the reference cannot rank them.) So both run over the same 32
/// first steps, SciPy's h0 (1 + k 1e-13), k = 0..31
/// (tests/data/radau_fd_ensemble_scipy.json, written by
/// scripts/radau_fd_ensemble_scipy.py), and the two ensembles of errors are
/// compared by rank: kane's may not be the larger at the family-wise 5 %
/// level over the 28 runs (no standard score above 2.91), nor on the whole
/// (the mean score times √28 at most 1.645, the one-sided 5 % point).
#[test]
fn errors_no_worse_than_scipys_over_round_off() {
    let data = reference();
    let ensemble: serde_json::Value =
        serde_json::from_str(include_str!("data/radau_fd_ensemble_scipy.json")).unwrap();
    let perturbation = ensemble["perturbation"].as_f64().unwrap();
    let (mut failures, mut scores) = (Vec::new(), Vec::new());
    for (name, f) in PROBLEMS {
        for r in ensemble[name]["runs"].as_array().unwrap() {
            let get = |k: &str| r[k].as_f64().unwrap();
            let (rtol, atol, h0) = (get("rtol"), get("atol"), get("h0"));
            let theirs = floats(&r["errors"]);
            let ours: Vec<f64> = (0..theirs.len())
                .map(|k| {
                    let h = h0 * (1.0 + k as f64 * perturbation);
                    run_from(
                        f,
                        &data[name],
                        rtol,
                        atol,
                        NewtonConvergence::Scipy,
                        Some(h),
                    )
                    .unwrap()
                    .1
                })
                .collect();
            let p = probability_larger(&ours, &theirs);
            let z = rank_score(p, ours.len(), theirs.len());
            eprintln!(
                "{name} {rtol:.0e}: median error {:.4e} (SciPy {:.4e}, reference resolution {:.1e}), P(kane's larger) {p:.3}, score {z:+.2}",
                median(&ours),
                median(&theirs),
                get("resolution")
            );
            if z.is_nan() || z > FAMILY_WISE_5_PERCENT_OF_28 {
                failures.push(format!("{name} rtol {rtol:e}: score {z:.2}"));
            }
            scores.push(z);
        }
    }
    let pooled = scores.iter().sum::<f64>() / (scores.len() as f64).sqrt();
    eprintln!("pooled score {pooled:+.2} over {} runs", scores.len());
    assert_eq!(scores.len(), 28);
    assert!(pooled <= 1.645, "pooled score {pooled:.2}");
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_rank_statistic_sees_a_shift() {
    let a: Vec<f64> = (0..32).map(|k| 1.0 + k as f64).collect();
    let shifted: Vec<f64> = a.iter().map(|x| x + 10.0).collect();
    assert_eq!(probability_larger(&a, &a), 0.5);
    assert_eq!(rank_score(0.5, 32, 32), 0.0);
    let p = probability_larger(&shifted, &a);
    // 33..=42 lie above all 32 of a; x in 11..=32 above x − 1 of them and
    // level with one.
    let expected = (10.0 * 32.0 + (11..=32).map(|x| x as f64 - 0.5).sum::<f64>()) / 1024.0;
    assert!((p - expected).abs() < 1e-15, "{p} against {expected}");
    assert!(rank_score(p, 32, 32) > FAMILY_WISE_5_PERCENT_OF_28);
    assert!(probability_larger(&a, &shifted) < 0.5);
    assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
    assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
}

/// Hairer and Wanner's Newton test (`NewtonConvergence::HairerWanner`)
/// against the default (SciPy's) on the four problems at every rtol of the
/// data, with finite differences: the error at t_end within the tolerance
/// asked for, and fewer evaluations in all (each run may take a few more:
/// its first iterations stop early, so it takes other steps).
#[test]
fn hairer_wanners_newton_test_is_cheaper_within_the_tolerance() {
    let data = reference();
    let mut failures = Vec::new();
    for (name, f) in PROBLEMS {
        let problem = &data[name];
        let (mut scipy_total, mut hw_total) = (0, 0);
        for r in problem["runs"].as_array().unwrap() {
            let get = |k: &str| r[k].as_f64().unwrap();
            let (rtol, atol) = (get("rtol"), get("atol"));
            let (s, _) = run(f, problem, rtol, atol).unwrap();
            let (h, err) = run_from(
                f,
                problem,
                rtol,
                atol,
                NewtonConvergence::HairerWanner,
                None,
            )
            .unwrap();
            eprintln!(
                "{name} {rtol:.0e}: evaluations {} (SciPy's test {}), error {err:.3e}",
                h.rhs_evaluations, s.rhs_evaluations
            );
            scipy_total += s.rhs_evaluations;
            hw_total += h.rhs_evaluations;
            if err.is_nan() || err >= 1.0 {
                failures.push(format!("{name} rtol {rtol:e}: error {err:.3e}"));
            }
        }
        if hw_total >= scipy_total {
            failures.push(format!(
                "{name}: {hw_total} evaluations in all, SciPy's test {scipy_total}"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
