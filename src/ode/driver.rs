//! The integration driver shared by all steppers: output, post-step hook,
//! events and statistics.

use super::{OdeSystem, Stats, Stepper, first_non_finite};
use crate::Error;

/// Which states an integration records in [`Solution::t`] / [`Solution::y`].
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// The initial state and the state after every accepted step (after the
    /// post-step hook), plus the terminal event point if one stops the run.
    Steps,
    /// The states at these times, taken from the dense output between steps,
    /// so the step sequence is the same as without them (like `ode45` with a
    /// vector `tspan`). The times must lie in the span and be strictly
    /// monotonic in the direction of integration; `t0` and `t_end` may be
    /// among them. Times after an early stop are not recorded.
    Times(Vec<f64>),
    /// Uniform output every `dt` (> 0): at t0, t0 ± dt, t0 ± 2dt, ... and at
    /// `t_end` (a multiple of dt within 1e-9·dt of `t_end` is replaced by it).
    /// The times are generated as the integration proceeds, not stored; more
    /// than [`Output::MAX_INTERVAL_OUTPUTS`] of them is an
    /// [`Error::TooManyOutputs`].
    Interval(f64),
    /// Only the final state (at `t_end`, or where the integration stopped).
    Final,
}

impl Output {
    /// Largest number of output points [`Output::Interval`] may ask for
    /// (10^8: with the states, at least 1.6 GB of output).
    pub const MAX_INTERVAL_OUTPUTS: usize = 100_000_000;
}

/// What the post-step hook asks of the driver.
///
/// The variants differ in what the driver assumes about the state `y` the
/// hook was given and about the derivative f(t, y) the stepper cached at the
/// step end (the FSAL derivative of [`Rk45`](super::Rk45) and
/// [`Rk4`](super::Rk4)):
///
/// | variant      | `y`       | f(t, y)   | finiteness check, events re-evaluated | [`Stepper::state_modified`] |
/// |--------------|-----------|-----------|------|-----|
/// | `Continue`   | untouched | unchanged | no   | no  |
/// | `Modified`   | changed   | changed   | yes  | yes (one extra f evaluation for the built-in steppers) |
/// | `Projected`  | changed   | unchanged | yes  | no  |
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PostStep {
    /// The state was left untouched; go on. (A hook that did change it must
    /// not return this: the change would escape the finiteness check and the
    /// event functions.)
    Continue,
    /// The state was changed in any way; the driver checks that it is
    /// finite, the stepper recomputes what it cached from the old state (the
    /// FSAL derivative: one more evaluation of f per call), the event
    /// functions are re-evaluated on the new state, and the integration goes
    /// on.
    Modified,
    /// The state was changed in a way that leaves f(t, y) unchanged (for
    /// example renormalizing quaternions when f depends on q only through
    /// q/|q|): as for [`Modified`](Self::Modified) the driver checks that the
    /// state is finite and re-evaluates the event functions on it, but the
    /// cached derivative stays valid and is not recomputed (no
    /// [`Stepper::state_modified`], no extra evaluation of f).
    ///
    /// The driver cannot check the promise: if f does change, the next step
    /// starts from a stale derivative (an O(h) error in its first stage,
    /// which for [`Rk45`](super::Rk45) also shows in the error estimate).
    /// Equality up to round-off, as after a renormalization, is fine.
    Projected,
    /// Stop the integration here, with the state as the hook left it.
    Stop,
}

/// Which sign changes of an event function count, in the direction of
/// integration (so for `t_end < t0`, "rising" means g grows as t decreases).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Both.
    Any,
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
}

/// A boxed event function g(t, y).
type EventFn<'a> = Box<dyn FnMut(f64, &[f64]) -> f64 + 'a>;

/// A boxed post-step hook.
type HookFn<'a> = Box<dyn FnMut(f64, &mut [f64]) -> Result<PostStep, Error> + 'a>;

/// An event: a sign change of a user function g(t, y) between two accepted
/// steps.
///
/// The root is located on the stepper's dense output with Brent's method
/// (at most 100 interpolations per root) to the time tolerance
/// [`time_tolerance`](Self::time_tolerance) (default 0: as far as round-off
/// allows, about 2·eps·|t|). A sign change is seen only if g differs in sign
/// at two consecutive step ends: two roots within one step cancel out (limit
/// `h_max` if that matters). A root exactly at a step end is reported once.
pub struct Event<'a> {
    g: EventFn<'a>,
    direction: Direction,
    terminal: bool,
    t_tol: f64,
}

impl std::fmt::Debug for Event<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Event")
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .field("t_tol", &self.t_tol)
            .finish_non_exhaustive()
    }
}

impl<'a> Event<'a> {
    /// An event on any sign change of `g`, reported without stopping.
    pub fn new(g: impl FnMut(f64, &[f64]) -> f64 + 'a) -> Self {
        Self {
            g: Box::new(g),
            direction: Direction::Any,
            terminal: false,
            t_tol: 0.0,
        }
    }

    /// Stops the integration at the root.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }

    /// Counts only sign changes in `direction`.
    pub fn direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Absolute tolerance on the event time (a negative or NaN value counts
    /// as 0).
    pub fn time_tolerance(mut self, t_tol: f64) -> Self {
        self.t_tol = if t_tol > 0.0 { t_tol } else { 0.0 };
        self
    }

    fn crossed(&self, g0: f64, g1: f64) -> bool {
        let up = g0 < 0.0 && g1 >= 0.0;
        let down = g0 > 0.0 && g1 <= 0.0;
        match self.direction {
            Direction::Any => up || down,
            Direction::Rising => up,
            Direction::Falling => down,
        }
    }
}

/// An event that occurred.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    /// Index of the event, in the order of [`Integrator::event`] calls.
    pub index: usize,
    /// Time of the root.
    pub t: f64,
    /// State at the root (from the dense output).
    pub y: Vec<f64>,
}

/// Why an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Termination {
    /// `t_end` was reached.
    Completed,
    /// A terminal event stopped it.
    Event {
        /// Index of the event.
        index: usize,
        /// Time of the root, where the integration stopped.
        t: f64,
    },
    /// The post-step hook returned [`PostStep::Stop`].
    Stopped {
        /// Time of the step end where it stopped.
        t: f64,
    },
}

/// The result of an integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// State dimension.
    pub dim: usize,
    /// Output times, as selected by [`Output`].
    pub t: Vec<f64>,
    /// Output states, row after row: the state at `t[i]` is
    /// `y[i * dim..(i + 1) * dim]` (see [`y_at`](Self::y_at)).
    pub y: Vec<f64>,
    /// Time where the integration ended.
    pub t_final: f64,
    /// State where the integration ended.
    pub y_final: Vec<f64>,
    /// Events that occurred, in time order.
    pub events: Vec<EventHit>,
    /// Work counters.
    pub stats: Stats,
    /// Why the integration ended.
    pub termination: Termination,
}

impl Solution {
    /// Number of output points.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no output points.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The state at output point `i`, or `None` if `i >= len()` (or the
    /// public fields were changed so that `y` has no row `i`).
    pub fn y_at(&self, i: usize) -> Option<&[f64]> {
        if i >= self.len() {
            return None;
        }
        let start = i.checked_mul(self.dim)?;
        self.y.get(start..start.checked_add(self.dim)?)
    }

    /// Output points as `(t, y)` pairs.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &[f64])> + '_ {
        // `max(1)`: `chunks` rejects 0; a zero-dimensional state has empty rows.
        self.t.iter().copied().zip(
            self.y
                .chunks(self.dim.max(1))
                .chain(std::iter::repeat(&[][..])),
        )
    }

    fn push(&mut self, t: f64, y: &[f64]) {
        self.t.push(t);
        self.y.extend_from_slice(y);
    }
}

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
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), Error> {
        self.count += 1;
        self.sys.rhs(t, y, dydt)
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
/// 2. the post-step hook may modify the state at t_{n+1} or stop; after
///    [`PostStep::Modified`] or [`PostStep::Projected`] the new state is
///    checked for finiteness and the event functions are re-evaluated on it,
///    and after [`PostStep::Modified`] only, the stepper's
///    [`Stepper::state_modified`] is called;
/// 3. requested output times in (t_n, t_{n+1}) are taken from the dense output
///    (of the step as computed, before the hook), a time equal to t_{n+1} and
///    [`Output::Steps`] take the state after the hook.
///
/// Defaults: [`Output::Steps`], at most 100 000 accepted steps (as Hairer's
/// DOPRI5), no hook, no events.
///
/// ```
/// use kane::ode::{Event, FnSystem, Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
///
/// // Rotation on the unit circle, projected back onto it after every step.
/// let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
///     d[0] = -y[1];
///     d[1] = y[0];
/// });
/// let opts = Rk45Options {
///     tol: Tolerances { rtol: 1e-8, atol: 1e-10.into() },
///     ..Default::default()
/// };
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
///     .event(Event::new(|_t, y| y[1]).direction(kane::ode::Direction::Falling))
///     .run(&mut sys, &mut stepper, 0.0, &[1.0, 0.0], 10.0)?;
/// assert_eq!(sol.len(), 101);
/// assert!((sol.events[0].t - std::f64::consts::PI).abs() < 1e-6);
/// assert!((sol.y_final[0] - 10f64.cos()).abs() < 1e-6);
/// # Ok::<(), kane::Error>(())
/// ```
pub struct Integrator<'a> {
    output: Output,
    max_steps: usize,
    post_step: Option<HookFn<'a>>,
    events: Vec<Event<'a>>,
}

impl std::fmt::Debug for Integrator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Integrator")
            .field("output", &self.output)
            .field("max_steps", &self.max_steps)
            .field("post_step", &self.post_step.is_some())
            .field("events", &self.events)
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

/// Interpolations allowed per event root.
const MAX_ROOT_ITERATIONS: usize = 100;

impl<'a> Integrator<'a> {
    /// A driver with the defaults listed on [`Integrator`].
    pub fn new() -> Self {
        Self {
            output: Output::Steps,
            max_steps: DEFAULT_MAX_STEPS,
            post_step: None,
            events: Vec::new(),
        }
    }

    /// Selects the recorded output.
    pub fn output(mut self, output: Output) -> Self {
        self.output = output;
        self
    }

    /// Limits the number of accepted steps; reaching it before `t_end` is an
    /// [`Error::TooManySteps`].
    pub fn max_steps(mut self, max_steps: usize) -> Self {
        self.max_steps = max_steps;
        self
    }

    /// Sets the hook `hook(t, y)` called after each accepted step with the new
    /// state, which it may modify (returning [`PostStep::Modified`], or
    /// [`PostStep::Projected`] if f(t, y) is unchanged by it) or end the
    /// integration with ([`PostStep::Stop`]). An error it returns ends the
    /// integration with that error.
    pub fn post_step(
        mut self,
        hook: impl FnMut(f64, &mut [f64]) -> Result<PostStep, Error> + 'a,
    ) -> Self {
        self.post_step = Some(Box::new(hook));
        self
    }

    /// Adds an event; its index in [`EventHit::index`] is the number of
    /// events added before it.
    pub fn event(mut self, event: Event<'a>) -> Self {
        self.events.push(event);
        self
    }

    /// Integrates `sys` with `stepper` from `(t0, y0)` to `t_end` (which may
    /// be less than `t0`).
    ///
    /// # Errors
    /// [`Error::InvalidSpan`] for a non-finite `t0`, `t_end` or `t_end − t0`;
    /// [`Error::StateLength`] if `y0` does not have `sys.dim()` components (or
    /// the stepper was sized for another dimension); [`Error::NonFiniteState`]
    /// for a non-finite `y0` or a hook that leaves one;
    /// [`Error::OutputTimeOutsideSpan`], [`Error::OutputTimesNotMonotonic`],
    /// [`Error::InvalidStepSize`] (output interval),
    /// [`Error::TooManyOutputs`] for bad output requests;
    /// [`Error::DenseOutputUnavailable`] if output times or events are asked
    /// of a stepper without dense output; [`Error::TooManySteps`];
    /// [`Error::NonFiniteEvent`]; [`Error::StepperNoProgress`]; and whatever
    /// the stepper, the system or the hook return
    /// ([`Error::NonFiniteDerivative`], [`Error::StepSizeTooSmall`], ...).
    pub fn run<S, M>(
        &mut self,
        sys: &mut S,
        stepper: &mut M,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<Solution, Error>
    where
        S: OdeSystem + ?Sized,
        M: Stepper + ?Sized,
    {
        if !(t0.is_finite() && t_end.is_finite() && (t_end - t0).is_finite()) {
            return Err(Error::InvalidSpan { t0, t_end });
        }
        let n = sys.dim();
        if y0.len() != n {
            return Err(Error::StateLength {
                what: "y0",
                expected: n,
                found: y0.len(),
            });
        }
        if let Some((index, value)) = first_non_finite(y0) {
            return Err(Error::NonFiniteState {
                what: "y0",
                index,
                value,
            });
        }
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let Integrator {
            output,
            max_steps,
            post_step,
            events,
        } = self;
        let times = output_times(output, t0, t_end, dir)?;
        let record_steps = matches!(output, Output::Steps);
        let needs_dense = times.get(0).is_some() || !events.is_empty();

        let mut sys = Counted { sys, count: 0 };
        let mut stats = Stats::default();
        // Reserved up front only up to a bound: an early stop may need far
        // less than requested.
        let reserve = times.len().min(RESERVE_OUTPUTS);
        let mut sol = Solution {
            dim: n,
            t: Vec::with_capacity(reserve),
            y: Vec::with_capacity(reserve.saturating_mul(n).min(RESERVE_OUTPUTS)),
            t_final: t0,
            y_final: Vec::new(),
            events: Vec::new(),
            stats,
            termination: Termination::Completed,
        };
        let mut y = y0.to_vec();
        let mut tmp = vec![0.0; n];
        let mut g_prev = vec![0.0; events.len()];
        let mut g_new = vec![0.0; events.len()];
        let mut hits: Vec<(f64, usize)> = Vec::with_capacity(events.len());
        let mut next_out = 0;

        if record_steps {
            sol.push(t0, &y);
        }
        if times.get(0) == Some(t0) {
            sol.push(t0, &y);
            next_out = 1;
        }
        for (k, ev) in events.iter_mut().enumerate() {
            g_prev[k] = eval_event(ev, k, t0, &y)?;
        }

        let mut t = t0;
        if t0 != t_end {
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
                    return Err(Error::TooManySteps {
                        t,
                        max_steps: *max_steps,
                    });
                }
                let t_old = t;
                let t_new = stepper.step(&mut sys, t, &mut y, t_end, &mut stats)?;
                if !((t_new - t_old) * dir > 0.0 && (t_new - t_end) * dir <= 0.0) {
                    return Err(Error::StepperNoProgress {
                        t: t_old,
                        t_new,
                        t_end,
                    });
                }
                stats.accepted_steps += 1;

                // 1. Events, on the step as computed.
                let mut terminal = None;
                if !events.is_empty() {
                    hits.clear();
                    for (k, ev) in events.iter_mut().enumerate() {
                        g_new[k] = eval_event(ev, k, t_new, &y)?;
                        if ev.crossed(g_prev[k], g_new[k]) {
                            let root = locate_root(
                                ev, k, &*stepper, &mut tmp, t_old, g_prev[k], t_new, g_new[k],
                            )?;
                            hits.push((root, k));
                        }
                    }
                    hits.sort_unstable_by(|a, b| ((a.0 - b.0) * dir).total_cmp(&0.0));
                    for &(tr, k) in &hits {
                        if tr == t_new {
                            tmp.copy_from_slice(&y);
                        } else {
                            stepper.dense_output(tr, &mut tmp)?;
                        }
                        sol.events.push(EventHit {
                            index: k,
                            t: tr,
                            y: tmp.clone(),
                        });
                        if events[k].terminal {
                            terminal = Some((k, tr));
                            break;
                        }
                    }
                }
                if let Some((k, tr)) = terminal {
                    while let Some(to) = times.get(next_out)
                        && (to - tr) * dir <= 0.0
                    {
                        stepper.dense_output(to, &mut tmp)?;
                        sol.push(to, &tmp);
                        next_out += 1;
                    }
                    if tr != t_new {
                        stepper.dense_output(tr, &mut y)?;
                    }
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
                    match hook(t_new, &mut y)? {
                        PostStep::Continue => {}
                        action @ (PostStep::Modified | PostStep::Projected) => {
                            if let Some((index, value)) = first_non_finite(&y) {
                                return Err(Error::NonFiniteState {
                                    what: "y (after the post-step hook)",
                                    index,
                                    value,
                                });
                            }
                            if action == PostStep::Modified {
                                stepper.state_modified(&mut sys, t_new, &y)?;
                            }
                            for (k, ev) in events.iter_mut().enumerate() {
                                g_new[k] = eval_event(ev, k, t_new, &y)?;
                            }
                        }
                        PostStep::Stop => stop = true,
                    }
                }

                // 3. Output.
                while let Some(tr) = times.get(next_out)
                    && (tr - t_new) * dir <= 0.0
                {
                    if tr == t_new {
                        sol.push(tr, &y);
                    } else {
                        stepper.dense_output(tr, &mut tmp)?;
                        sol.push(tr, &tmp);
                    }
                    next_out += 1;
                }
                if record_steps {
                    sol.push(t_new, &y);
                }
                std::mem::swap(&mut g_prev, &mut g_new);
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
        Ok(sol)
    }
}

/// Output points reserved up front, at most.
const RESERVE_OUTPUTS: usize = 1 << 16;

/// The requested output times, in the direction of integration.
enum OutputTimes<'a> {
    /// Step-wise or final output: no requested times.
    None,
    /// The list of [`Output::Times`].
    List(&'a [f64]),
    /// [`Output::Interval`]: `count` times t0 + dir·k·dt, the last replaced
    /// by `t_end` (if there is more than one).
    Grid {
        t0: f64,
        t_end: f64,
        step: f64,
        count: usize,
    },
}

impl OutputTimes<'_> {
    fn len(&self) -> usize {
        match self {
            OutputTimes::None => 0,
            OutputTimes::List(times) => times.len(),
            &OutputTimes::Grid { count, .. } => count,
        }
    }

    /// The k-th output time.
    fn get(&self, k: usize) -> Option<f64> {
        match self {
            OutputTimes::None => None,
            OutputTimes::List(times) => times.get(k).copied(),
            &OutputTimes::Grid {
                t0,
                t_end,
                step,
                count,
            } => {
                if k >= count {
                    None
                } else if k == 0 {
                    Some(t0)
                } else if k == count - 1 {
                    Some(t_end)
                } else {
                    // count ≤ MAX_INTERVAL_OUTPUTS: k is exact in f64. The
                    // clamp guards against round-off past t_end, which would
                    // hide the output at t_end.
                    let t = t0 + k as f64 * step;
                    Some(if (t - t_end) * step > 0.0 { t_end } else { t })
                }
            }
        }
    }
}

/// The requested output times, validated.
fn output_times(output: &Output, t0: f64, t_end: f64, dir: f64) -> Result<OutputTimes<'_>, Error> {
    match output {
        Output::Steps | Output::Final => Ok(OutputTimes::None),
        Output::Times(times) => {
            for (index, &time) in times.iter().enumerate() {
                if !(time.is_finite() && (time - t0) * dir >= 0.0 && (time - t_end) * dir <= 0.0) {
                    return Err(Error::OutputTimeOutsideSpan {
                        index,
                        time,
                        t0,
                        t_end,
                    });
                }
                if index > 0 && (time - times[index - 1]) * dir <= 0.0 {
                    return Err(Error::OutputTimesNotMonotonic {
                        index,
                        time,
                        previous: times[index - 1],
                    });
                }
            }
            Ok(OutputTimes::List(times))
        }
        &Output::Interval(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(Error::InvalidStepSize {
                    name: "output interval",
                    value: dt,
                });
            }
            let span = (t_end - t0).abs();
            // Multiples of dt in the span: t0 + k dt for k = 0..=m.
            let m = (span / dt).floor();
            let max = Output::MAX_INTERVAL_OUTPUTS;
            // m + 2 bounds the count.
            if !m.is_finite() || m + 2.0 > max as f64 {
                return Err(Error::TooManyOutputs {
                    dt,
                    t0,
                    t_end,
                    count: m + 2.0,
                    max,
                });
            }
            let m = m as usize;
            // The last multiple is replaced by t_end when within 1e-9 dt of
            // it (unless it is t0 itself); otherwise t_end follows it.
            let near = span - m as f64 * dt <= 1e-9 * dt;
            let count = if near && (m > 0 || span == 0.0) {
                m + 1
            } else {
                m + 2
            };
            Ok(OutputTimes::Grid {
                t0,
                t_end,
                step: dir * dt,
                count,
            })
        }
    }
}

fn eval_event(ev: &mut Event<'_>, index: usize, t: f64, y: &[f64]) -> Result<f64, Error> {
    let value = (ev.g)(t, y);
    if !value.is_finite() {
        return Err(Error::NonFiniteEvent { index, t, value });
    }
    Ok(value)
}

/// Brent's method (Brent 1973, as `zbrent` in Numerical Recipes) for the root
/// of g(s, y(s)) on the dense output, bracketed by `(a, ga)` and `(b, gb)`.
#[allow(clippy::too_many_arguments)]
fn locate_root<M: Stepper + ?Sized>(
    ev: &mut Event<'_>,
    index: usize,
    stepper: &M,
    y: &mut [f64],
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
) -> Result<f64, Error> {
    // Round-off floor so that the loop ends even at t = 0.
    let tol = ev.t_tol.max(f64::EPSILON * (b - a).abs());
    let mut phi = |s: f64| -> Result<f64, Error> {
        stepper.dense_output(s, y)?;
        eval_event(ev, index, s, y)
    };
    let (mut a, mut b, mut fa, mut fb) = (a, b, ga, gb);
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_ROOT_ITERATIONS {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or secant if only two points.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = phi(b)?;
    }
    Ok(b)
}
