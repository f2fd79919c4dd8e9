//! Radau5's Newton convergence tests (`NewtonConvergence`): SciPy's by
//! default (at least two iterations per attempt), Hairer and Wanner's
//! (the first iteration may end the iteration, judged by the contraction
//! factor carried from the last measured rate), on a stiff linear system
//! whose exact solution is known; the factor starts afresh with every
//! integration and after a change of state. The four problems of SciPy's
//! comparison are in `ode_radau5_fd.rs`.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use kane::ode::{
    Integrator, NewtonConvergence, OdeError, OdeSystem, Output, PostStep, Radau5, Radau5Options,
    Stats, Tolerances,
};

/// y' = A (y − g(t)) + g'(t), g = (cos t, sin t), A = [[−1000, 1], [0, −2]],
/// with its exact Jacobian: the solution from y(0) = g(0) is g. Records the
/// time of every evaluation of f.
#[derive(Default)]
struct Linear {
    times: Rc<RefCell<Vec<f64>>>,
}

const A: [[f64; 2]; 2] = [[-1000.0, 1.0], [0.0, -2.0]];

impl OdeSystem for Linear {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        self.times.borrow_mut().push(t);
        let (g, dg) = ([t.cos(), t.sin()], [-t.sin(), t.cos()]);
        for i in 0..2 {
            d[i] = A[i][0] * (y[0] - g[0]) + A[i][1] * (y[1] - g[1]) + dg[i];
        }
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
        // Column-major.
        jac.copy_from_slice(&[A[0][0], A[1][0], A[0][1], A[1][1]]);
        Ok(())
    }
}

fn options(newton: NewtonConvergence) -> Radau5Options {
    options_atol(newton, 1e-10)
}

fn options_atol(newton: NewtonConvergence, atol: f64) -> Radau5Options {
    Radau5Options::with_tol(Tolerances {
        rtol: 1e-8,
        atol: atol.into(),
    })
    .with_newton_convergence(newton)
}

/// Over [0, 10] from g(0): the statistics and the largest distance from g
/// at the accepted steps, relative to the tolerance's scale.
fn run(stepper: &mut Radau5) -> (Stats, f64) {
    let sol = Integrator::new()
        .output(Output::Steps)
        .run(&mut Linear::default(), stepper, 0.0, &[1.0, 0.0], 10.0)
        .unwrap();
    let err = sol
        .t
        .iter()
        .zip(sol.y.chunks(2))
        .map(|(t, y)| {
            let g = [t.cos(), t.sin()];
            (0..2)
                .map(|i| (y[i] - g[i]).abs() / (1e-10 + 1e-8 * g[i].abs()))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    (sol.stats, err)
}

#[test]
fn the_default_is_scipys_test() {
    assert_eq!(NewtonConvergence::default(), NewtonConvergence::Scipy);
    assert_eq!(
        Radau5Options::default().newton_convergence,
        NewtonConvergence::Scipy
    );
}

/// With the exact Jacobian of a linear system one iteration solves the
/// stages (the second correction is round-off): SciPy's test still takes
/// two per step (6 evaluations, and 1 at the new point), Hairer and
/// Wanner's stops after the first once a rate has been measured, and
/// measures one again every few steps (the carried factor grows by the
/// power 0.8 at each attempt without one). Both stay on the solution.
#[test]
fn hairer_wanner_stops_after_one_iteration_when_the_rate_allows() {
    let mut per_step = Vec::new();
    for newton in [NewtonConvergence::Scipy, NewtonConvergence::HairerWanner] {
        let mut stepper = Radau5::new(2, options(newton)).unwrap();
        let (s, err) = run(&mut stepper);
        assert!(err < 10.0, "{newton:?}: {err} tolerances from the solution");
        per_step.push(s.rhs_evaluations as f64 / (s.accepted_steps + s.rejected_steps) as f64);
    }
    eprintln!(
        "evaluations per attempt: SciPy's test {:.3}, Hairer and Wanner's {:.3}",
        per_step[0], per_step[1]
    );
    // SciPy: 7 per accepted step (6 per rejected one), and f at the start
    // and the initial-step estimate.
    assert!(per_step[0] >= 6.9, "SciPy's test: {per_step:?}");
    // Hairer–Wanner: 4 per one-iteration step, 7 per two-iteration one,
    // about a third of the steps with two (4.98 per attempt when written):
    // the carried factor does make it measure a rate again.
    assert!(per_step[1] > 4.5 && per_step[1] < 5.5, "{per_step:?}");
}

/// The carried factor starts at 1 in every integration: a stepper whose
/// last integration ended right after a step that measured a rate of
/// round-off size (a second iteration of a linear system) still takes two
/// iterations at the first attempt of the next one (from a zero guess),
/// and that integration takes the steps of a fresh stepper.
#[test]
fn every_integration_starts_the_factor_afresh() {
    // A loose atol keeps the first correction small enough in the scaled
    // norm for a carried round-off rate to end it after one iteration.
    let options = options_atol(NewtonConvergence::HairerWanner, 1e-5);
    let mut stepper = Radau5::new(2, options.clone()).unwrap();
    let mut sys = Linear::default();
    let times = sys.times.clone();
    let mut steps = 0;
    let stopped = Cell::new(false);
    Integrator::new()
        .output(Output::Final)
        .post_step(|t, _y| {
            steps += 1;
            let v = times.borrow();
            let n = v.len();
            let two = n > 7 && v[n - 1] == t && v[n - 7..n - 4] == v[n - 4..n - 1];
            Ok(if steps > 20 && two {
                stopped.set(true);
                PostStep::Stop
            } else {
                PostStep::Continue
            })
        })
        .run(&mut sys, &mut stepper, 0.0, &[1.0, 0.0], 10.0)
        .unwrap();
    assert!(stopped.get());
    let again = Linear::default();
    let times = again.times.clone();
    let mut again = again;
    let reused = Integrator::new()
        .output(Output::Final)
        .run(&mut again, &mut stepper, 0.0, &[1.0, 0.0], 1.0)
        .unwrap();
    // f(0), the initial step's probe, then the first attempt: its three
    // stage times twice.
    let v = times.borrow();
    assert_eq!(v[2..5], v[5..8], "{:?}", &v[..8]);
    let mut fresh = Radau5::new(2, options).unwrap();
    let new = Integrator::new()
        .output(Output::Final)
        .run(&mut Linear::default(), &mut fresh, 0.0, &[1.0, 0.0], 1.0)
        .unwrap();
    assert_eq!(reused.stats, new.stats);
    assert_eq!(reused.y_final, new.y_final);
}

/// After a change of state the factor starts at 1 again: the first attempt
/// from the new state (with a zero starting guess) measures a rate, so its
/// three stage times are evaluated twice, although the step before it
/// measured a rate of round-off size (a second iteration of a linear
/// system), which carried over would end the next attempt after one.
#[test]
fn a_change_of_state_measures_the_rate_afresh() {
    // A loose atol keeps the first correction from the zero guess small
    // enough in the scaled norm for a carried round-off rate to end it.
    let options = options_atol(NewtonConvergence::HairerWanner, 1e-5);
    let mut stepper = Radau5::new(2, options).unwrap();
    let mut sys = Linear::default();
    let times = sys.times.clone();
    let changed_at = Cell::new(None);
    let mut steps = 0;
    // Whether the step just accepted (into t) took two iterations: its
    // evaluations end with three stage times twice, then f at t.
    let two_iterations = |t: f64| {
        let v = times.borrow();
        let n = v.len();
        n > 7 && v[n - 1] == t && v[n - 7..n - 4] == v[n - 4..n - 1]
    };
    Integrator::new()
        .output(Output::Final)
        .post_step(|t, y| {
            steps += 1;
            Ok(
                if steps > 20 && changed_at.get().is_none() && two_iterations(t) {
                    changed_at.set(Some(t));
                    y[0] += 1e-6;
                    PostStep::Modified
                } else {
                    PostStep::Continue
                },
            )
        })
        .run(&mut sys, &mut stepper, 0.0, &[1.0, 0.0], 10.0)
        .unwrap();
    let t1 = changed_at.get().unwrap();
    let times = times.borrow();
    // The last stage (t1), f at the accepted state (t1), then f at the new
    // state (t1).
    let p = times.windows(3).position(|w| w == [t1; 3]).unwrap();
    // The first attempt from the new state: two iterations, the same three
    // stage times twice.
    let after = &times[p + 3..p + 9];
    assert_eq!(after[..3], after[3..], "{after:?}");
}
