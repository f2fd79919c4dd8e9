//! Events: sign changes of user functions g(t, y), located on the dense
//! output between accepted steps.

use super::{OdeError, Stepper};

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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventHit {
    /// Index of the event, in the order of [`Integrator::event`](super::Integrator::event) calls.
    pub index: usize,
    /// Time of the root.
    pub t: f64,
    /// State at the root (from the dense output).
    pub y: Vec<f64>,
}

/// Interpolations allowed per event root.
const MAX_ROOT_ITERATIONS: usize = 100;

/// The events of one integration with their last values.
pub(crate) struct EventSet<'e, 'a> {
    events: &'e mut [Event<'a>],
    g_prev: Vec<f64>,
    g_new: Vec<f64>,
    hits: Vec<(f64, usize)>,
}

impl<'e, 'a> EventSet<'e, 'a> {
    /// Evaluates every event at the initial point.
    pub(crate) fn new(events: &'e mut [Event<'a>], t0: f64, y0: &[f64]) -> Result<Self, OdeError> {
        let m = events.len();
        let mut set = Self {
            events,
            g_prev: vec![0.0; m],
            g_new: vec![0.0; m],
            hits: Vec::with_capacity(m),
        };
        for (k, ev) in set.events.iter_mut().enumerate() {
            set.g_prev[k] = eval_event(ev, k, t0, y0)?;
        }
        Ok(set)
    }

    /// Evaluates the events at the end `(t_new, y)` of the step from `t_old`,
    /// locates the sign changes on the stepper's dense output and appends
    /// them to `out` in time order, up to and including the first terminal
    /// one, whose index and time are returned. `tmp` is scratch of the
    /// state's length.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn after_step<M: Stepper + ?Sized>(
        &mut self,
        stepper: &M,
        t_old: f64,
        t_new: f64,
        y: &[f64],
        dir: f64,
        tmp: &mut [f64],
        out: &mut Vec<EventHit>,
    ) -> Result<Option<(usize, f64)>, OdeError> {
        if self.events.is_empty() {
            return Ok(None);
        }
        self.hits.clear();
        for (k, ev) in self.events.iter_mut().enumerate() {
            self.g_new[k] = eval_event(ev, k, t_new, y)?;
            if ev.crossed(self.g_prev[k], self.g_new[k]) {
                let root = locate_root(
                    ev,
                    k,
                    stepper,
                    tmp,
                    t_old,
                    self.g_prev[k],
                    t_new,
                    self.g_new[k],
                )?;
                self.hits.push((root, k));
            }
        }
        self.hits
            .sort_unstable_by(|a, b| ((a.0 - b.0) * dir).total_cmp(&0.0));
        for &(tr, k) in &self.hits {
            if tr == t_new {
                tmp.copy_from_slice(y);
            } else {
                stepper.dense_output(tr, tmp)?;
            }
            out.push(EventHit {
                index: k,
                t: tr,
                y: tmp.to_vec(),
            });
            if self.events[k].terminal {
                return Ok(Some((k, tr)));
            }
        }
        Ok(None)
    }

    /// Re-evaluates the events at the step end after the state was changed
    /// there.
    pub(crate) fn reevaluate(&mut self, t: f64, y: &[f64]) -> Result<(), OdeError> {
        for (k, ev) in self.events.iter_mut().enumerate() {
            self.g_new[k] = eval_event(ev, k, t, y)?;
        }
        Ok(())
    }

    /// The step end's values become the previous ones.
    pub(crate) fn advance(&mut self) {
        std::mem::swap(&mut self.g_prev, &mut self.g_new);
    }
}

fn eval_event(ev: &mut Event<'_>, index: usize, t: f64, y: &[f64]) -> Result<f64, OdeError> {
    let value = (ev.g)(t, y);
    if !value.is_finite() {
        return Err(OdeError::NonFiniteEvent { index, t, value });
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
) -> Result<f64, OdeError> {
    // Round-off floor so that the loop ends even at t = 0.
    let tol = ev.t_tol.max(f64::EPSILON * (b - a).abs());
    let mut phi = |s: f64| -> Result<f64, OdeError> {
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
