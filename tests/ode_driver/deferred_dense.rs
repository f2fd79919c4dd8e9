//! Dopri5's deferred dense output: the driver forms the interpolant only on
//! the steps whose dense output it uses, from the same numbers in the same
//! operations as a stepper that forms it on every step.

use kane::ode::{OdeError, OdeSystem, Stats, Stepper};

use super::*;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The output of an integration with requested times (deferred dense
/// output) is, bit for bit, the eager stepper's dense output at those times
/// on the same steps, and so is a kept dense output (formed on every step).
#[test]
fn deferred_dense_output_is_the_eager_one() {
    let (t_end, y0) = (20.0, [1.0, 0.0]);
    let times: Vec<f64> = (1..40).map(|i| 0.5 * i as f64 + 0.0123).collect();
    let run = |keep: bool| {
        let mut integrator = Integrator::new().output(Output::Times(times.clone()));
        if keep {
            integrator = integrator.keep_dense_output();
        }
        let mut st = rk45(2, 1e-7, 1e-9);
        integrator
            .run(&mut oscillator(), &mut st, 0.0, &y0, t_end)
            .unwrap()
    };
    let (lazy, kept) = (run(false), run(true));
    assert_eq!(lazy.t, times);
    assert_eq!(bits(&lazy.y), bits(&kept.y));

    // The eager stepper, driven by hand over the same steps.
    let (mut sys, mut st) = (oscillator(), rk45(2, 1e-7, 1e-9));
    let mut stats = Stats::default();
    let (mut t, mut y) = (0.0, y0);
    let mut eager = Vec::new();
    let mut next = times.iter().peekable();
    let mut steps = 0;
    while t < t_end {
        let t_new = st.step(&mut sys, t, &mut y, t_end, &mut stats).unwrap();
        steps += 1;
        while let Some(&&to) = next.peek()
            && to < t_new
        {
            let mut out = [0.0; 2];
            st.dense_output(to, &mut out).unwrap();
            eager.extend_from_slice(&out);
            next.next();
        }
        t = t_new;
    }
    assert_eq!(steps, lazy.stats.accepted_steps);
    // Most steps contain no requested time: those were not formed.
    assert!(steps > 2 * times.len(), "{steps} steps");
    assert_eq!(bits(&eager), bits(&lazy.y));
}

/// A system whose derivative is NaN from `t = 0.5` on, so that a step
/// there fails (after the stepper's retries) with an error.
struct NanAfterHalf;

impl OdeSystem for NanAfterHalf {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        d[0] = if t < 0.5 { -y[0] } else { f64::NAN };
        Ok(())
    }
}

/// Used directly, a stepper forms the dense output on every step; asked to
/// defer, it refuses an unprepared step, and a step whose stages were
/// overwritten before it was prepared (here by a failed step) stays
/// refused: never another step's polynomial.
#[test]
fn deferred_dense_output_refuses_what_is_not_formed() {
    let mut sys = oscillator();
    let mut eager = rk45(2, 1e-7, 1e-9);
    let mut lazy = eager.clone();
    assert!(lazy.defer_dense_output());
    let mut stats = Stats::default();
    let (mut y1, mut y2) = ([1.0, 0.0], [1.0, 0.0]);
    let t1 = eager
        .step(&mut sys, 0.0, &mut y1, 20.0, &mut stats)
        .unwrap();
    let t2 = lazy.step(&mut sys, 0.0, &mut y2, 20.0, &mut stats).unwrap();
    assert_eq!((t1.to_bits(), bits(&y1)), (t2.to_bits(), bits(&y2)));
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    assert_eq!(
        lazy.dense_output(0.5 * t2, &mut b),
        Err(OdeError::DenseOutputUnavailable)
    );
    assert!(lazy.interpolant().is_none());
    lazy.prepare_dense_output(&mut sys).unwrap();
    eager.dense_output(0.5 * t1, &mut a).unwrap();
    lazy.dense_output(0.5 * t2, &mut b).unwrap();
    assert_eq!(bits(&a), bits(&b));
    let (ea, la) = (eager.interpolant().unwrap(), lazy.interpolant().unwrap());
    assert_eq!(bits(ea.coefficients), bits(la.coefficients));
    // Preparing twice changes nothing.
    lazy.prepare_dense_output(&mut sys).unwrap();
    lazy.dense_output(0.5 * t2, &mut b).unwrap();
    assert_eq!(bits(&a), bits(&b));
    // The next step is pending until prepared, then it is the eager one.
    let t3 = lazy.step(&mut sys, t2, &mut y2, 20.0, &mut stats).unwrap();
    eager.step(&mut sys, t1, &mut y1, 20.0, &mut stats).unwrap();
    let mid = 0.5 * (t2 + t3);
    assert_eq!(
        lazy.dense_output(mid, &mut b),
        Err(OdeError::DenseOutputUnavailable)
    );
    lazy.prepare_dense_output(&mut sys).unwrap();
    eager.dense_output(mid, &mut a).unwrap();
    lazy.dense_output(mid, &mut b).unwrap();
    assert_eq!(bits(&a), bits(&b));

    // A step that fails after an unprepared one: nothing can be formed.
    let mut sys = NanAfterHalf;
    let mut lazy = rk45(1, 1e-6, 1e-9);
    assert!(lazy.defer_dense_output());
    let (mut t, mut y) = (0.0, [1.0]);
    let mut t_prev = t;
    let err = loop {
        match lazy.step(&mut sys, t, &mut y, 1.0, &mut stats) {
            Ok(t_new) => (t_prev, t) = (t, t_new),
            Err(e) => break e,
        }
    };
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { .. }),
        "{err:?}"
    );
    let mut out = [0.0];
    lazy.prepare_dense_output(&mut sys).unwrap();
    assert_eq!(
        lazy.dense_output(0.5 * (t_prev + t), &mut out),
        Err(OdeError::DenseOutputUnavailable)
    );
    assert!(lazy.interpolant().is_none());
}

/// DOP853 under the same rule: after a pending (deferred, unprepared) step,
/// a failed attempt leaves the stepper with the pending step's time and
/// size but an older step's coefficients; its dense output is refused,
/// never that older polynomial evaluated on the newer step.
#[test]
fn dop853_refuses_a_dense_output_lost_to_a_failed_step() {
    use kane::ode::{Dop853, Dop853Options, Tolerances};
    let tol = Tolerances {
        rtol: 1e-6,
        atol: 1e-9.into(),
    };
    let mut stats = Stats::default();
    let mut sys = NanAfterHalf;
    let mut lazy = Dop853::new(1, Dop853Options::scipy(tol.clone())).unwrap();
    assert!(lazy.defer_dense_output());
    let mut y = [1.0];
    // One step prepared (its coefficients formed), the later ones pending.
    let t1 = lazy.step(&mut sys, 0.0, &mut y, 1.0, &mut stats).unwrap();
    lazy.prepare_dense_output(&mut sys).unwrap();
    let mut out = [0.0];
    lazy.dense_output(0.5 * t1, &mut out).unwrap();
    assert!((out[0] - (-0.5 * t1).exp()).abs() < 1e-6, "{out:?}");
    let (mut t_prev, mut t) = (0.0, t1);
    let err = loop {
        match lazy.step(&mut sys, t, &mut y, 1.0, &mut stats) {
            Ok(t_new) => (t_prev, t) = (t, t_new),
            Err(e) => break e,
        }
    };
    assert!(t_prev > 0.0, "at least two steps before the failure");
    assert!(
        matches!(err, OdeError::NonFiniteDerivative { .. }),
        "{err:?}"
    );
    lazy.prepare_dense_output(&mut sys).unwrap();
    assert_eq!(
        lazy.dense_output(0.5 * (t_prev + t), &mut out),
        Err(OdeError::DenseOutputUnavailable)
    );
    assert!(lazy.interpolant().is_none());
    // The eager stepper over the same steps still answers after the failure
    // (its coefficients were formed on every accepted step).
    let mut eager = Dop853::new(1, Dop853Options::scipy(tol)).unwrap();
    let (mut te, mut ye) = (0.0, [1.0]);
    while let Ok(t_new) = eager.step(&mut sys, te, &mut ye, 1.0, &mut stats) {
        te = t_new;
    }
    assert_eq!(te.to_bits(), t.to_bits());
    eager.dense_output(0.5 * (t_prev + t), &mut out).unwrap();
    assert!(out[0].is_finite());
}

/// A DOP853 stepper reused for a second run starts clean: nothing of the
/// first run's last (pending) step stays, so the second run's output is the
/// same, bit for bit, as a fresh stepper's.
#[test]
fn dop853_reused_for_a_second_run_starts_clean() {
    use kane::ode::{Dop853, Dop853Options, Tolerances};
    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-10.into(),
    };
    let times: Vec<f64> = (1..8).map(|i| 0.7 * i as f64 + 0.01).collect();
    let run = |st: &mut Dop853| {
        Integrator::new()
            .output(Output::Times(times.clone()))
            .run(&mut oscillator(), st, 0.0, &[1.0, 0.0], 6.0)
            .unwrap()
    };
    let mut reused = Dop853::new(2, Dop853Options::scipy(tol.clone())).unwrap();
    let first = run(&mut reused);
    let second = run(&mut reused);
    let fresh = run(&mut Dop853::new(2, Dop853Options::scipy(tol)).unwrap());
    assert_eq!(bits(&second.y), bits(&fresh.y));
    assert_eq!(bits(&first.y), bits(&fresh.y));
}
