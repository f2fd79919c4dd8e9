//! Radau5's Jacobian refresh rules (`JacobianRefresh`): SciPy's rule by
//! default, a lower contraction-rate threshold, and a Jacobian after every
//! accepted step; where each Jacobian is taken, how many, the refused
//! thresholds, and the solutions against SciPy's `Radau` on Van der Pol
//! (μ = 1000, tests/data/radau_scipy.json).

use kane::ode::{
    FnSystem, Integrator, JacobianRefresh, NewtonConvergence, OdeError, OdeSystem, Output, Radau5,
    Radau5Options, Stats, Stepper, Tolerances,
};

#[path = "common/van_der_pol.rs"]
mod van_der_pol;
use van_der_pol::{MU, VanDerPol};

const SCIPY: JacobianRefresh = JacobianRefresh::WhenSlow { rate: 1e-3 };
const ANY_THIRD_ITERATION: JacobianRefresh = JacobianRefresh::WhenSlow { rate: 0.0 };

fn options(refresh: JacobianRefresh) -> Radau5Options {
    Radau5Options::with_tol(Tolerances {
        rtol: 1e-8,
        atol: 1e-8.into(),
    })
    .with_jacobian_refresh(refresh)
}

/// Van der Pol on [0, 20] with output at every step: the accepted times,
/// the statistics and the Jacobians' times.
fn run(refresh: JacobianRefresh) -> (Vec<f64>, Stats, Vec<f64>) {
    let mut sys = VanDerPol::default();
    let mut stepper = Radau5::new(2, options(refresh)).unwrap();
    let sol = Integrator::new()
        .output(Output::Steps)
        .run(&mut sys, &mut stepper, 0.0, &[2.0, 0.0], 20.0)
        .unwrap();
    (sol.t.clone(), sol.stats, sys.jacobian_times)
}

#[test]
fn the_default_is_scipys_rule() {
    assert_eq!(JacobianRefresh::default(), SCIPY);
    assert_eq!(Radau5Options::default().jacobian_refresh, SCIPY);
    let o = options(SCIPY);
    assert_eq!(o, Radau5Options::with_tol(o.step.tol.clone()));
}

#[test]
fn a_negative_or_non_finite_rate_is_refused_naming_it() {
    for rate in [-1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = Radau5::new(2, options(JacobianRefresh::WhenSlow { rate })).unwrap_err();
        match err {
            OdeError::InvalidJacobianRefresh { rate: r } => {
                assert!(r.to_bits() == rate.to_bits(), "{r} for {rate}")
            }
            e => panic!("{e:?} for {rate}"),
        }
        assert!(err.to_string().contains("refresh rate"), "{err}");
    }
    for rate in [0.0, 1e-3, f64::MAX] {
        assert!(Radau5::new(2, options(JacobianRefresh::WhenSlow { rate })).is_ok());
    }
}

/// Every rule takes each Jacobian where a step starts (t0 or an accepted
/// step's end), never twice at one state, and factors each (two LU
/// decompositions). A threshold never passed leaves only the Jacobians of
/// Newton failures; `EveryStep` takes one per accepted step after the
/// first at t0. (The threshold's own test, step by step, is the unit test
/// of `JacobianRefresh::renews`.)
#[test]
fn each_rule_takes_its_jacobians_where_steps_start() {
    let never = JacobianRefresh::WhenSlow { rate: f64::MAX };
    let mut counts = Vec::new();
    for refresh in [
        never,
        SCIPY,
        ANY_THIRD_ITERATION,
        JacobianRefresh::EveryStep,
    ] {
        let (times, stats, jts) = run(refresh);
        assert_eq!(jts.len(), stats.jacobian_evaluations, "{refresh:?}");
        for w in jts.windows(2) {
            assert!(
                w[0] < w[1],
                "{refresh:?}: two Jacobians at one state: {w:?}"
            );
        }
        for tj in &jts {
            assert!(times.contains(tj), "{refresh:?}: a Jacobian at t = {tj}");
        }
        assert!(2 * stats.jacobian_evaluations <= stats.lu_decompositions);
        counts.push((refresh, stats));
    }
    let j = |k: usize| counts[k].1.jacobian_evaluations;
    // No threshold is ever passed: Jacobians only after Newton failures.
    assert!(j(0) < j(1) / 10, "{counts:?}");
    assert!(j(1) < j(3) && j(2) < j(3), "{counts:?}");
    let every = &counts[3].1;
    assert_eq!(
        every.jacobian_evaluations,
        every.accepted_steps + 1,
        "{every:?}"
    );
}

/// On an affine problem the exact Jacobian is the same everywhere, so the
/// simplified Newton iteration converges in 2 iterations at every step
/// (the second only measures the rate): no rule but `EveryStep` renews it.
/// The last step, cut to land on t_end, is the exception under SciPy's
/// Newton test: it keeps the factors of the longer step (as SciPy's
/// `Radau` does), and where they do not contract the iteration takes a
/// fresh J. Under Hairer and Wanner's test the cut step factors anew and
/// needs none.
#[test]
fn an_affine_problem_needs_one_jacobian_unless_every_step_is_asked() {
    struct Affine(usize);
    impl OdeSystem for Affine {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
            d[0] = -1000.0 * (y[0] - t.cos());
            Ok(())
        }
        fn jacobian(
            &mut self,
            _t: f64,
            _y: &[f64],
            _f: &[f64],
            jac: &mut [f64],
            _work: &mut [f64],
        ) -> Result<(), OdeError> {
            self.0 += 1;
            jac[0] = -1000.0;
            Ok(())
        }
    }
    let t_end = 10.0;
    for newton in [NewtonConvergence::Scipy, NewtonConvergence::HairerWanner] {
        for refresh in [SCIPY, ANY_THIRD_ITERATION, JacobianRefresh::EveryStep] {
            let mut sys = Affine(0);
            let opts = Radau5Options::with_tol(Tolerances {
                rtol: 1e-8,
                atol: 1e-10.into(),
            })
            .with_jacobian_refresh(refresh)
            .with_newton_convergence(newton);
            let mut stepper = Radau5::new(1, opts).unwrap();
            let mut stats = Stats::default();
            let (mut t, mut y) = (0.0, vec![1.0]);
            stepper.init(&mut sys, t, &y, t_end).unwrap();
            // Jacobians after each step.
            let mut counts = Vec::new();
            while t < t_end {
                t = stepper
                    .step(&mut sys, t, &mut y, t_end, &mut stats)
                    .unwrap();
                counts.push(sys.0);
            }
            let exact = (1e6 * t_end.cos() + 1e3 * t_end.sin()) / (1e6 + 1.0);
            assert!((y[0] - exact).abs() < 1e-7, "{newton:?} {refresh:?}");
            // The stepper's statistics count its own work; the steps are
            // the driver's to count.
            let steps = counts.len();
            assert!(steps > 10);
            assert_eq!(sys.0, stats.jacobian_evaluations);
            let (before_last, last) = (counts[counts.len() - 2], counts[counts.len() - 1]);
            match refresh {
                // One at t0 and one after each accepted step.
                JacobianRefresh::EveryStep => assert_eq!(last, steps + 1, "{newton:?}: {counts:?}"),
                _ => {
                    assert_eq!(before_last, 1, "{newton:?} {refresh:?}: {counts:?}");
                    let cut = match newton {
                        NewtonConvergence::Scipy => 1,
                        NewtonConvergence::HairerWanner => 0,
                    };
                    assert_eq!(last, 1 + cut, "{newton:?} {refresh:?}: {counts:?}");
                }
            }
        }
    }
}

/// Every rule follows SciPy's `Radau` at the reference's output times
/// (within the relaxation oscillation's phase error, as the SciPy-rule
/// test in tests/ode_radau5.rs).
#[test]
fn every_rule_integrates_van_der_pol_as_scipy() {
    let r: serde_json::Value = serde_json::from_str(include_str!("data/radau_scipy.json")).unwrap();
    let vdp = &r["van_der_pol"];
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let times = floats(&vdp["t"]);
    let rows: Vec<Vec<f64>> = vdp["y"].as_array().unwrap().iter().map(floats).collect();
    for refresh in [SCIPY, ANY_THIRD_ITERATION, JacobianRefresh::EveryStep] {
        let mut stepper = Radau5::new(2, options(refresh)).unwrap();
        let sol = Integrator::new()
            .output(Output::Times(times.clone()))
            .run(
                &mut VanDerPol::default(),
                &mut stepper,
                0.0,
                &[2.0, 0.0],
                20.0,
            )
            .unwrap();
        for (i, (t, y)) in sol.iter().enumerate() {
            for k in 0..2 {
                let e = (y[k] - rows[i][k]).abs();
                assert!(
                    e < 1e-4 * (1.0 + rows[i][k].abs()),
                    "{refresh:?}, t = {t}, y[{k}] = {} vs SciPy {}",
                    y[k],
                    rows[i][k]
                );
            }
        }
    }
}

/// With finite differences every renewal costs n evaluations of f: more
/// evaluations in all with a Jacobian after every step.
#[test]
fn with_finite_differences_every_renewal_costs_evaluations() {
    let mut counts = Vec::new();
    for refresh in [SCIPY, JacobianRefresh::EveryStep] {
        let mut evaluations = 0usize;
        let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
            evaluations += 1;
            d[0] = y[1];
            d[1] = MU * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
        });
        let mut stepper = Radau5::new(2, options(refresh)).unwrap();
        let sol = Integrator::new()
            .output(Output::Final)
            .run(&mut sys, &mut stepper, 0.0, &[2.0, 0.0], 20.0)
            .unwrap();
        assert!(evaluations >= sol.stats.rhs_evaluations + 2 * sol.stats.jacobian_evaluations);
        counts.push((evaluations, sol.stats.jacobian_evaluations));
    }
    assert!(counts[1].1 > counts[0].1, "{counts:?}");
    assert!(counts[1].0 > counts[0].0, "{counts:?}");
}
