//! The integration loop shared by all steppers: input checks, the step
//! loop, the post-step hook, and the hand-off to output and events.

use super::buffer::first_non_finite;
use super::events::EventSet;
use super::output::{RESERVE_OUTPUTS, Recorder, output_times, record_refined};
use super::{
    DenseOutput, Event, OdeError, OdeSystem, Output, PostStep, Solution, Stats, Stepper,
    Termination,
};

/// A boxed post-step hook.
type HookFn<'a> = Box<dyn FnMut(f64, &mut [f64]) -> Result<PostStep, OdeError> + 'a>;

/// Counts right-hand side evaluations for the driver's [`Stats`], whatever
/// the stepper.
struct Counted<'s, S: ?Sized> {
    sys: &'s mut S,
    count: usize,
}

impl<S: OdeSystem + ?Sized> OdeSystem for Counted<'_, S> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        self.count += 1;
        self.sys.rhs(t, y, dydt)
    }
    // Forwarded, so that a system's own Jacobian is used (the evaluations of
    // a finite-difference one are then the system's, not counted here).
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        self.sys.jacobian(t, y, f, jac, work)
    }
}

/// The integration driver, used with every [`Stepper`].
///
/// Set up with builder methods, then [`run`](Self::run). Per accepted step
/// from t_n to t_{n+1}, in this order:
///
/// 1. events are evaluated at t_{n+1}; sign changes are located on the dense
///    output and recorded; the first terminal one ends the integration there
///    (outputs up to the root are recorded, the hook is not called);
/// 2. the post-step hook may modify the state at t_{n+1} or stop; the state
///    it leaves is checked for finiteness; after [`PostStep::Modified`] or
///    [`PostStep::Projected`] the event functions are re-evaluated on it,
///    and after [`PostStep::Modified`] only, the stepper's
///    [`Stepper::state_modified`] is called;
/// 3. requested output times in (t_n, t_{n+1}) are taken from the dense output
///    (of the step as computed, before the hook), a time equal to t_{n+1} and
///    [`Output::Steps`] take the state after the hook;
/// 4. with [`keep_dense_output`](Self::keep_dense_output), the step's
///    interpolant is stored in the [`Solution::dense`] output.
///
/// Defaults: [`Output::Steps`], at most 100 000 accepted steps (as Hairer's
/// DOPRI5), no hook, no events, no kept dense output.
///
/// ```
/// use kane_ode::{Event, FnSystem, Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
///
/// // Rotation on the unit circle, projected back onto it after every step.
/// let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
///     d[0] = -y[1];
///     d[1] = y[0];
/// });
/// let opts = Rk45Options::with_tol(Tolerances { rtol: 1e-8, atol: 1e-10.into() });
/// let mut stepper = Rk45::new(2, opts)?;
/// let times: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
/// let sol = Integrator::new()
///     .output(Output::Times(times))
///     .post_step(|_t, y| {
///         let r = y[0].hypot(y[1]);
///         y[0] /= r;
///         y[1] /= r;
///         Ok(PostStep::Modified)
///     })
///     // y[1] = sin t falls through zero at t = pi.
///     .event(Event::new(|_t, y| y[1]).direction(kane_ode::Direction::Falling))
///     .run(&mut sys, &mut stepper, 0.0, &[1.0, 0.0], 10.0)?;
/// assert_eq!(sol.len(), 101);
/// assert!((sol.events[0].t - std::f64::consts::PI).abs() < 1e-6);
/// assert!((sol.y_final[0] - 10f64.cos()).abs() < 1e-6);
/// # Ok::<(), kane_ode::OdeError>(())
/// ```
pub struct Integrator<'a> {
    output: Output,
    max_steps: usize,
    post_step: Option<HookFn<'a>>,
    events: Vec<Event<'a>>,
    keep_dense: bool,
}

impl std::fmt::Debug for Integrator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Integrator")
            .field("output", &self.output)
            .field("max_steps", &self.max_steps)
            .field("post_step", &self.post_step.is_some())
            .field("events", &self.events)
            .field("keep_dense", &self.keep_dense)
            .finish()
    }
}

impl Default for Integrator<'_> {
    fn default() -> Self {
        Self::new()
    }
}

/// Default limit on accepted steps (Hairer's DOPRI5 `nmax`).
const DEFAULT_MAX_STEPS: usize = 100_000;

impl<'a> Integrator<'a> {
    /// A driver with the defaults listed on [`Integrator`].
    pub fn new() -> Self {
        Self {
            output: Output::Steps,
            max_steps: DEFAULT_MAX_STEPS,
            post_step: None,
            events: Vec::new(),
            keep_dense: false,
        }
    }

    /// Selects the recorded output.
    pub fn output(mut self, output: Output) -> Self {
        self.output = output;
        self
    }

    /// Limits the number of accepted steps; reaching it before `t_end` is an
    /// [`OdeError::TooManySteps`].
    pub fn max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Keeps every accepted step's interpolant in [`Solution::dense`], so
    /// that the solution can be evaluated at any time of the span after the
    /// run ([`Solution::eval`], [`DenseOutput::eval`]; SciPy's
    /// `dense_output=True`). Costs memory per step (see [`DenseOutput`]);
    /// the steps taken are the same. A stepper without a storable
    /// interpolant ([`Stepper::interpolant`]) fails with
    /// [`OdeError::DenseOutputUnavailable`].
    ///
    /// ```
    /// use kane_ode::{FnSystem, Integrator, Output, Rk45, Rk45Options};
    ///
    /// let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
    /// let sol = Integrator::new()
    ///     .output(Output::Final)
    ///     .keep_dense_output()
    ///     .run(&mut sys, &mut Rk45::new(1, Rk45Options::default())?, 0.0, &[1.0], 2.0)?;
    /// let mut y = [0.0];
    /// sol.eval(0.7, &mut y)?;
    /// assert!((y[0] - (-0.7f64).exp()).abs() < 1e-3);
    /// assert!(sol.eval(2.5, &mut y).is_err()); // outside the span
    /// # Ok::<(), kane_ode::OdeError>(())
    /// ```
    pub fn keep_dense_output(mut self) -> Self {
        self.keep_dense = true;
        self
    }

    /// Sets the hook `hook(t, y)` called after each accepted step with the new
    /// state, which it may modify (returning [`PostStep::Modified`], or
    /// [`PostStep::Projected`] if f(t, y) is unchanged by it) or end the
    /// integration with ([`PostStep::Stop`]). An error it returns ends the
    /// integration with that error (a `kane::Error` converts with `?`).
    pub fn post_step(
        mut self,
        hook: impl FnMut(f64, &mut [f64]) -> Result<PostStep, OdeError> + 'a,
    ) -> Self {
        self.post_step = Some(Box::new(hook));
        self
    }

    /// Adds an event; its index in [`EventHit::index`](super::EventHit::index)
    /// is the number of events added before it.
    pub fn event(mut self, event: Event<'a>) -> Self {
        self.events.push(event);
        self
    }

    /// Integrates `sys` with `stepper` from `(t0, y0)` to `t_end` (which may
    /// be less than `t0`). `stepper` may be a `Box<dyn Stepper>`.
    ///
    /// # Errors
    /// [`OdeError::InvalidSpan`] for a non-finite `t0`, `t_end` or `t_end − t0`;
    /// [`OdeError::StateLength`] if `y0` does not have `sys.dim()` components (or
    /// the stepper was sized for another dimension); [`OdeError::NonFiniteState`]
    /// for a non-finite `y0`; [`OdeError::NonFiniteAfterHook`] for a hook that
    /// leaves one; [`OdeError::OutputTimeOutsideSpan`],
    /// [`OdeError::OutputTimesNotMonotonic`], [`OdeError::InvalidStepSize`]
    /// (output interval), [`OdeError::TooManyOutputs`] for bad output requests;
    /// [`OdeError::DenseOutputUnavailable`] if output times, events or a kept
    /// dense output are asked of a stepper without dense output;
    /// [`OdeError::TooManySteps`]; [`OdeError::NonFiniteEvent`];
    /// [`OdeError::StepperNoProgress`]; and whatever the stepper, the system or
    /// the hook return ([`OdeError::NonFiniteDerivative`],
    /// [`OdeError::StepSizeTooSmall`], [`OdeError::System`], ...).
    pub fn run<S, M>(
        &mut self,
        sys: &mut S,
        stepper: &mut M,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<Solution, OdeError>
    where
        S: OdeSystem + ?Sized,
        M: Stepper + ?Sized,
    {
        if !(t0.is_finite() && t_end.is_finite() && (t_end - t0).is_finite()) {
            return Err(OdeError::InvalidSpan { t0, t_end });
        }
        let n = sys.dim();
        if y0.len() != n {
            return Err(OdeError::StateLength {
                what: "y0",
                expected: n,
                found: y0.len(),
            });
        }
        if let Some((index, value)) = first_non_finite(y0) {
            return Err(OdeError::NonFiniteState {
                what: "y0",
                index,
                value,
            });
        }
        sys.check_initial_state(t0, y0)?;
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let Integrator {
            output,
            max_steps,
            post_step,
            events,
            keep_dense,
        } = self;
        let mut recorder = Recorder::new(output_times(output, t0, t_end, dir)?, dir);
        let record_steps = matches!(output, Output::Steps | Output::Refine(_));
        let refine = match *output {
            Output::Refine(n) => n,
            _ => 1,
        };
        let has_events = !events.is_empty();
        let needs_dense = recorder.has_times() || has_events || refine > 1;

        let mut sys = Counted { sys, count: 0 };
        let mut stats = Stats::default();
        // Reserved up front only up to a bound: an early stop may need far
        // less than requested.
        let reserve = recorder.len().min(RESERVE_OUTPUTS);
        let mut sol = Solution {
            dim: n,
            t: Vec::with_capacity(reserve),
            y: Vec::with_capacity(reserve.saturating_mul(n).min(RESERVE_OUTPUTS)),
            t_final: t0,
            y_final: Vec::new(),
            events: Vec::new(),
            stats,
            termination: Termination::Completed,
            dense: None,
        };
        let mut dense = keep_dense.then(|| DenseOutput::new(t0, y0));
        let mut y = y0.to_vec();
        let mut tmp = vec![0.0; n];

        if record_steps {
            sol.push(t0, &y);
        }
        recorder.record_through(&mut sol, &*stepper, t0, y0, &mut tmp)?;
        let mut events = EventSet::new(events, t0, &y)?;

        let mut t = t0;
        if t0 != t_end {
            stepper.set_dense_output(needs_dense || *keep_dense);
            // Steps that need no dense output then skip its cost (Dop853's
            // three extra stages): only output times force it per step.
            let deferred = (needs_dense || *keep_dense) && stepper.defer_dense_output();
            let every_step = *keep_dense || has_events || refine > 1;
            stepper.init(&mut sys, t0, &y, t_end)?;
            if needs_dense {
                // Fails early for a stepper without dense output.
                stepper.dense_output(t0, &mut tmp)?;
            }
            loop {
                if t == t_end {
                    break;
                }
                if stats.accepted_steps >= *max_steps {
                    return Err(OdeError::TooManySteps {
                        t,
                        max_steps: *max_steps,
                    });
                }
                let t_old = t;
                let t_new = stepper.step(&mut sys, t, &mut y, t_end, &mut stats)?;
                if !((t_new - t_old) * dir > 0.0 && (t_new - t_end) * dir <= 0.0) {
                    return Err(OdeError::StepperNoProgress {
                        t: t_old,
                        t_new,
                        t_end,
                    });
                }
                stats.accepted_steps += 1;
                // Formed before the hook can change the state.
                if deferred && (every_step || recorder.needs_dense_before(t_new)) {
                    stepper.prepare_dense_output(&mut sys)?;
                }
                if let Some(dense) = dense.as_mut() {
                    let ip = stepper
                        .interpolant()
                        .ok_or(OdeError::DenseOutputUnavailable)?;
                    dense.push(&ip, t_new)?;
                }

                // 1. Events, on the step as computed.
                if let Some((k, tr)) = events.after_step(
                    &*stepper,
                    t_old,
                    t_new,
                    &y,
                    dir,
                    &mut tmp,
                    &mut sol.events,
                )? {
                    if tr != t_new {
                        stepper.dense_output(tr, &mut y)?;
                    }
                    if let Some(dense) = dense.as_mut() {
                        dense.truncate_last(tr);
                    }
                    recorder.record_through(&mut sol, &*stepper, tr, &y, &mut tmp)?;
                    record_refined(&mut sol, &*stepper, refine, t_old, t_new, tr, &mut tmp)?;
                    t = tr;
                    if record_steps {
                        sol.push(t, &y);
                    }
                    sol.termination = Termination::Event { index: k, t: tr };
                    break;
                }

                // 2. The post-step hook.
                let mut stop = false;
                if let Some(hook) = post_step.as_mut() {
                    let action = hook(t_new, &mut y)?;
                    if let Some((index, value)) = first_non_finite(&y) {
                        return Err(OdeError::NonFiniteAfterHook {
                            t: t_new,
                            index,
                            value,
                        });
                    }
                    match action {
                        PostStep::Continue => {}
                        PostStep::Modified | PostStep::Projected => {
                            if action == PostStep::Modified {
                                stepper.state_modified(&mut sys, t_new, &y)?;
                            }
                            events.reevaluate(t_new, &y)?;
                        }
                        PostStep::Stop => stop = true,
                    }
                }

                // 3. Output.
                recorder.record_through(&mut sol, &*stepper, t_new, &y, &mut tmp)?;
                record_refined(&mut sol, &*stepper, refine, t_old, t_new, t_new, &mut tmp)?;
                if record_steps {
                    sol.push(t_new, &y);
                }
                events.advance();
                t = t_new;
                if stop {
                    sol.termination = Termination::Stopped { t };
                    break;
                }
            }
        }
        if matches!(output, Output::Final) {
            sol.push(t, &y);
        }
        stats.rhs_evaluations = sys.count;
        sol.stats = stats;
        sol.t_final = t;
        sol.y_final = y;
        sol.dense = dense;
        Ok(sol)
    }
}
