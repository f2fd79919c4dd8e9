//! The ODE-layer shorthand: N initial value problems of one system, with
//! any stepper and output rule.

use super::{Batch, BatchError, Outcome};
use crate::Error;
use crate::ode::{Integrator, OdeSystem, Solution, Stepper};

/// An initial value problem `dy/dt = f(t, y)`, `y(t0) = y0`, integrated
/// from `t0` to `t_end` (either side of `t0`): one case of
/// [`Batch::integrate`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct InitialValue {
    /// Start time.
    pub t0: f64,
    /// State at `t0`, of the system's dimension.
    pub y0: Vec<f64>,
    /// End time.
    pub t_end: f64,
}

impl Batch<'_> {
    /// Integrates every problem with a system built by `system` (one per
    /// worker thread, reused across its runs), a stepper built per run by
    /// `stepper(dim)` (`dim` the system's dimension; e.g.
    /// `|n| Rk45::new(n, opts)`), and the driver `integrator(&problem)` (its
    /// output rule, post-step hook and events, per run); the outcomes come
    /// in the order of `problems`, each the [`Solution`] of
    /// [`Integrator::run`] or its error.
    ///
    /// The stepper is built per run rather than reused, so that a result
    /// cannot depend on what an earlier run left in it (a last step size, a
    /// controller's memory). Allocation per run: the stepper's stage buffers
    /// (a few vectors of length `dim`), the driver, and the solution's
    /// output; per worker: the system (for a
    /// [`MultibodySystem`](crate::MultibodySystem), its workspace). The
    /// system's `f(t, y)` must depend on `(t, y)` alone (see the
    /// [module docs](super), "Deterministic").
    ///
    /// For N parameter sets or N models, use [`Batch::run`] and build the
    /// system inside the run (see [`run_cases`](crate::models::space_robot::run_cases)).
    ///
    /// ```
    /// use kane::batch::{Batch, InitialValue, RunError};
    /// use kane::ode::{FnSystem, Integrator, Output, Rk4, Rk4Step};
    ///
    /// // y' = y², y(0) = y0: the solution y0 / (1 − y0 t) blows up at
    /// // t = 1/y0, inside the span for y0 = 2 only.
    /// let problems: Vec<InitialValue> = [0.5, 2.0, 0.25]
    ///     .iter()
    ///     .map(|&y0| InitialValue { t0: 0.0, y0: vec![y0], t_end: 1.0 })
    ///     .collect();
    /// let outcomes = Batch::new().integrate(
    ///     &problems,
    ///     || Ok(FnSystem::new(1, |_t, y: &[f64], dydt: &mut [f64]| dydt[0] = y[0] * y[0])),
    ///     |n| Rk4::new(n, Rk4Step::Steps(1000)),
    ///     |_| Integrator::new().output(Output::Final),
    /// )?;
    /// let y = |k: usize| outcomes[k].value().map(|s| s.y_final[0]);
    /// assert!((y(0).unwrap() - 1.0).abs() < 1e-9); // 0.5 / (1 − 0.5)
    /// assert!(matches!(outcomes[1].result, Err(RunError::Failed(_))));
    /// assert!((y(2).unwrap() - 1.0 / 3.0).abs() < 1e-9);
    /// # Ok::<(), kane::batch::BatchError>(())
    /// ```
    ///
    /// # Errors
    /// [`BatchError`] only if the batch cannot start.
    pub fn integrate<'i, S, M, E, FS, FM, FI>(
        &self,
        problems: &[InitialValue],
        system: FS,
        stepper: FM,
        integrator: FI,
    ) -> Result<Vec<Outcome<Solution>>, BatchError>
    where
        S: OdeSystem,
        M: Stepper,
        E: Into<Error>,
        FS: Fn() -> Result<S, Error> + Sync,
        FM: Fn(usize) -> Result<M, E> + Sync,
        FI: Fn(&InitialValue) -> Integrator<'i> + Sync,
    {
        self.run(problems, system, |sys, problem| {
            let mut stepper = stepper(sys.dim()).map_err(Into::into)?;
            let mut driver = integrator(problem);
            Ok(driver.run(sys, &mut stepper, problem.t0, &problem.y0, problem.t_end)?)
        })
    }
}
