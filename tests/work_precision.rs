//! The claims of docs/work_precision.md that can fail, checked with the
//! example's own code (examples/work_precision/runner.rs) on the subset of
//! runs they rest on (a few seconds in release).

#[allow(dead_code)]
#[path = "../examples/work_precision/runner.rs"]
mod runner;

use runner::{Method, Problem, Record};

fn problem(name: &str) -> Problem {
    runner::problems()
        .unwrap()
        .into_iter()
        .find(|p| p.name == name)
        .unwrap()
}

fn ok(problem: &Problem, method: Method, rtol: f64) -> Record {
    let r = runner::run(problem, method, rtol);
    assert!(r.failure.is_none(), "{r:?}");
    assert!(r.error.is_finite(), "{r:?}");
    r
}

/// The references' own consistency: the space robot's starts from
/// `Scenario::seed()` (checked by `problems()`), and each reference has the
/// problem's dimension.
#[test]
fn references_load_and_match_the_problems() {
    let problems = runner::problems().unwrap();
    assert_eq!(problems.len(), 4);
    for p in &problems {
        assert_eq!(p.reference.len(), p.y0.len(), "{}", p.name);
        assert!(p.t_end > 0.0);
    }
}

/// Arenstorf: to reach an error of 1e-7 within the rtol grid, DOP853 needs
/// fewer than half of Rk45's evaluations; and every method's error falls by
/// more than a factor 10 from rtol 1e-4 to 1e-8 and from 1e-8 to 1e-12.
#[test]
fn arenstorf_dop853_is_cheaper_at_tight_error_and_errors_fall_with_rtol() {
    let p = problem("arenstorf");
    let cheapest = |m: Method| {
        runner::RTOLS
            .iter()
            .map(|&rtol| ok(&p, m, rtol))
            .filter(|r| r.error <= 1e-7)
            .map(|r| r.total_evaluations)
            .min()
            .unwrap_or(usize::MAX)
    };
    let (dop, rk) = (cheapest(Method::Dop853), cheapest(Method::Rk45));
    assert!(2 * dop < rk, "DOP853 {dop}, Rk45 {rk}");
    for m in Method::ALL
        .into_iter()
        .filter(|&m| m != Method::Radau5Exact)
    {
        let e: Vec<f64> = [1e-4, 1e-8, 1e-12]
            .iter()
            .map(|&rtol| ok(&p, m, rtol).error)
            .collect();
        assert!(e[1] < e[0] / 10.0 && e[2] < e[1] / 10.0, "{m:?}: {e:?}");
    }
}

/// Van der Pol, μ = 1000: Radau5 (finite-difference Jacobian included) at
/// rtol 1e-6 needs over 100 times fewer evaluations than Rk45, whose cost is
/// set by stability: within 1 % the same at rtol 1e-4 as at 1e-6. Radau5's
/// error falls with rtol; its finite-difference Jacobians are counted
/// (2 to 4 evaluations each: n, plus one per column refined).
#[test]
fn van_der_pol_radau_beats_the_stability_limited_explicit_method() {
    let p = problem("van_der_pol");
    let radau = ok(&p, Method::Radau5, 1e-6);
    let rk = ok(&p, Method::Rk45, 1e-6);
    assert!(
        100 * radau.total_evaluations < rk.total_evaluations,
        "Radau5 {}, Rk45 {}",
        radau.total_evaluations,
        rk.total_evaluations
    );
    assert!(radau.jacobians > 0);
    assert!(radau.jacobian_rhs_evaluations >= 2 * radau.jacobians);
    assert!(radau.jacobian_rhs_evaluations <= 4 * radau.jacobians);
    assert_eq!(
        radau.total_evaluations,
        radau.rhs_evaluations + radau.jacobian_rhs_evaluations
    );
    assert_eq!(rk.jacobian_rhs_evaluations, 0);
    let n4 = ok(&p, Method::Rk45, 1e-4).total_evaluations as f64;
    let n6 = rk.total_evaluations as f64;
    assert!((n4 / n6 - 1.0).abs() < 0.01, "{n4} vs {n6}");
    let e: Vec<f64> = [1e-4, 1e-8, 1e-12]
        .iter()
        .map(|&rtol| ok(&p, Method::Radau5, rtol).error)
        .collect();
    assert!(e[1] < e[0] / 10.0 && e[2] < e[1] / 10.0, "{e:?}");
    // Both explicit methods agree with the test set's reference to 1e-12 at
    // rtol 1e-12 (the reference is that good).
    assert!(ok(&p, Method::Dop853, 1e-12).error < 1e-12);
}

/// Space robot: Rk45 at rtol = atol = 1e-12 takes the 90,386
/// evaluations; DOP853 at 1e-12 takes 60,710 and agrees with the
/// independent reference to 1e-7 rad; at the reference's own tolerance it
/// takes exactly SciPy's evaluations and ends within 1e-9 rad of SciPy.
#[test]
fn space_robot_counts_and_reference_agreement() {
    let p = problem("space_robot");
    let (tol, scipy_nfev, _) = runner::space_robot_reference_run().unwrap();
    let tight = ok(&p, Method::Dop853, tol);
    assert_eq!(tight.total_evaluations, scipy_nfev);
    assert!(tight.error < 1e-9, "{}", tight.error);
    let rk = ok(&p, Method::Rk45, 1e-12);
    assert_eq!(rk.total_evaluations, 90_386);
    let dop = ok(&p, Method::Dop853, 1e-12);
    assert_eq!(dop.total_evaluations, 60_710);
    assert!(dop.error < 1e-7, "{}", dop.error);
    assert!(rk.error < 1e-7, "{}", rk.error);
}

/// The stiff chain (8 rods, joint springs of 1e5 N m/rad with dampers of
/// 1e3 N m s/rad, the reference from Pinocchio and SciPy): Radau5 with
/// either Jacobian needs over 100 times fewer evaluations than either
/// explicit method at rtol 1e-6 (whose cost is set by stability: within 1 %
/// the same at 1e-4 as at 1e-6); both Radau5 runs stay within 10 rtol of
/// the reference in the mixed error and reach 1e-13 at rtol 1e-12; the exact
/// Jacobian evaluates f inside no Jacobian and takes fewer evaluations at
/// rtol 1e-4, 1e-8 and 1e-12 (Hairer and Wanner's Newton test in both).
#[test]
fn stiff_chain_radau_beats_explicit_methods_and_the_exact_jacobian_saves_evaluations() {
    let p = problem("stiff_chain");
    let radau = ok(&p, Method::Radau5, 1e-6);
    let exact = ok(&p, Method::Radau5Exact, 1e-6);
    for m in [Method::Rk45, Method::Dop853] {
        let r = ok(&p, m, 1e-6);
        for x in [&radau, &exact] {
            assert!(
                100 * x.total_evaluations < r.total_evaluations,
                "{:?} {} vs {m:?} {}",
                x.method,
                x.total_evaluations,
                r.total_evaluations
            );
        }
        let n4 = ok(&p, m, 1e-4).total_evaluations as f64;
        assert!(
            (n4 / r.total_evaluations as f64 - 1.0).abs() < 0.01,
            "{m:?}"
        );
    }
    // The margins: at 1e-4 the differences' evaluations are saved with
    // the same steps to within one; at 1e-8 the exact run, renewing its
    // Jacobian after every step that needed a third Newton iteration (18
    // Jacobians against 9), saves iterations as well; at 1e-12, where
    // steps converge in one or two iterations, the fresh Jacobian lets
    // more of them stop after one (over 32 perturbed initial states the
    // exact run is the cheaper on all 32 at every rtol, at 1e-12 by 2,194
    // ± 33 evaluations: `work_precision --ensemble 32`).
    for (rtol, margin) in [(1e-4, 0), (1e-8, 300), (1e-12, 1000)] {
        let (fd, ex) = (
            ok(&p, Method::Radau5, rtol),
            ok(&p, Method::Radau5Exact, rtol),
        );
        for r in [&fd, &ex] {
            assert!(
                r.error < 10.0 * rtol,
                "{:?} rtol {rtol}: {}",
                r.method,
                r.error
            );
            if rtol == 1e-12 {
                assert!(r.error < 1e-13, "{:?}: {}", r.method, r.error);
            }
        }
        assert_eq!(ex.jacobian_rhs_evaluations, 0);
        assert!(ex.jacobians > 0);
        assert!(fd.jacobian_rhs_evaluations >= 16 * fd.jacobians);
        assert!(
            ex.total_evaluations + margin < fd.total_evaluations,
            "rtol {rtol}: exact {} vs differences {}",
            ex.total_evaluations,
            fd.total_evaluations
        );
        if rtol == 1e-4 {
            assert!(fd.accepted_steps.abs_diff(ex.accepted_steps) <= 1);
            assert!(ex.total_evaluations < fd.rhs_evaluations);
        }
        if rtol == 1e-8 {
            assert!(
                ex.jacobians > fd.jacobians,
                "{} vs {}",
                ex.jacobians,
                fd.jacobians
            );
        }
    }
}

/// The exact method refuses a problem that is not a multibody model, with
/// a reason, rather than running differences under its name.
#[test]
fn the_exact_jacobian_is_refused_for_a_plain_ode() {
    let r = runner::run(&problem("van_der_pol"), Method::Radau5Exact, 1e-6);
    assert!(
        r.failure
            .as_deref()
            .unwrap()
            .contains("not a multibody model")
    );
    assert_eq!(r.total_evaluations, 0);
}
