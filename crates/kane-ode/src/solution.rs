//! The result of an integration, and the dense output it may keep.

use super::interpolant::{InterpolantKind, eval_into};
use super::{Interpolant, OdeError, Stats, buffer::check_len};

/// Why an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// The post-step hook returned [`PostStep::Stop`](super::PostStep::Stop).
    Stopped {
        /// Time of the step end where it stopped.
        t: f64,
    },
}

/// The result of an integration.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Solution {
    /// State dimension.
    pub dim: usize,
    /// Output times, as selected by [`Output`](super::Output).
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
    /// The continuous solution over the span integrated, if it was asked for
    /// with [`Integrator::keep_dense_output`](super::Integrator::keep_dense_output).
    /// Not serialized (feature `serde`): a deserialized solution has none.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub dense: Option<DenseOutput>,
}

use super::EventHit;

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

    /// Writes the state at any time `t` of the span integrated into `out`,
    /// from the kept dense output (see [`DenseOutput::eval`]).
    ///
    /// # Errors
    /// [`OdeError::DenseOutputUnavailable`] if the run did not keep its dense
    /// output; the errors of [`DenseOutput::eval`].
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.dense
            .as_ref()
            .ok_or(OdeError::DenseOutputUnavailable)?
            .eval(t, out)
    }

    pub(crate) fn push(&mut self, t: f64, y: &[f64]) {
        self.t.push(t);
        self.y.extend_from_slice(y);
    }
}

/// One stored step: its interpolant's start, size and form, the end of the
/// part of the span it covers, and where its coefficients start.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t_start: f64,
    h: f64,
    t_stop: f64,
    kind: InterpolantKind,
    offset: usize,
}

/// The continuous solution of an integration (SciPy's `dense_output=True`):
/// each accepted step's interpolant, stored, so that the solution can be
/// evaluated at any time of the span after the run.
///
/// Within step n (from t_n to t_{n+1}) the value is that step's continuous
/// extension, exactly what [`Output::Times`](super::Output::Times) records
/// there; at a step end shared by two steps the earlier step's extension
/// is used. The extension is of the step as computed, before the post-step
/// hook (a state the hook changed at t_{n+1} shows only from step n+1 on).
/// A terminal event cuts the last step at the root.
///
/// Memory: one interpolant per accepted step (5·dim values for
/// [`Dopri5`](super::Dopri5), 8·dim for [`Dop853`](super::Dop853), 4·dim for
/// [`Rk4`](super::Rk4)), plus 5 values per step.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseOutput {
    dim: usize,
    t_start: f64,
    t_end: f64,
    /// The state at `t_start` (the value of a zero-length span).
    y_start: Vec<f64>,
    segments: Vec<Segment>,
    coefficients: Vec<f64>,
}

impl DenseOutput {
    pub(crate) fn new(t0: f64, y0: &[f64]) -> Self {
        Self {
            dim: y0.len(),
            t_start: t0,
            t_end: t0,
            y_start: y0.to_vec(),
            segments: Vec::new(),
            coefficients: Vec::new(),
        }
    }

    /// Appends the interpolant of the step just accepted, covering up to
    /// `t_stop`.
    pub(crate) fn push(&mut self, ip: &Interpolant<'_>, t_stop: f64) -> Result<(), OdeError> {
        let err = || OdeError::DimensionTooLarge {
            what: "the dense output",
            dim: self.dim,
        };
        check_len(
            "interpolant",
            ip.kind.vectors() * self.dim,
            ip.coefficients.len(),
        )?;
        self.segments.try_reserve(1).map_err(|_| err())?;
        self.coefficients
            .try_reserve(ip.coefficients.len())
            .map_err(|_| err())?;
        self.segments.push(Segment {
            t_start: ip.t_start,
            h: ip.h,
            t_stop,
            kind: ip.kind,
            offset: self.coefficients.len(),
        });
        self.coefficients.extend_from_slice(ip.coefficients);
        self.t_end = t_stop;
        Ok(())
    }

    /// Cuts the last step at `t_stop` (a terminal event).
    pub(crate) fn truncate_last(&mut self, t_stop: f64) {
        if let Some(s) = self.segments.last_mut() {
            s.t_stop = t_stop;
            self.t_end = t_stop;
        }
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The span covered, `(t_start, t_end)` (`t_end < t_start` for a
    /// backward integration).
    pub fn span(&self) -> (f64, f64) {
        (self.t_start, self.t_end)
    }

    /// Number of stored steps.
    pub fn steps(&self) -> usize {
        self.segments.len()
    }

    /// Writes the state at time `t` into `out` (of length
    /// [`dim`](Self::dim)).
    ///
    /// # Errors
    /// [`OdeError::OutsideDenseSpan`] for a `t` outside the span (or NaN),
    /// [`OdeError::StateLength`] for an `out` of the wrong length.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        check_len("dense output", self.dim, out.len())?;
        let dir = if self.t_end >= self.t_start {
            1.0
        } else {
            -1.0
        };
        if !((t - self.t_start) * dir >= 0.0 && (t - self.t_end) * dir <= 0.0) {
            return Err(OdeError::OutsideDenseSpan {
                t,
                t_start: self.t_start,
                t_end: self.t_end,
            });
        }
        // The first step whose end is at or past t.
        let i = self
            .segments
            .partition_point(|s| (s.t_stop - t) * dir < 0.0);
        let Some(s) = self.segments.get(i) else {
            out.copy_from_slice(&self.y_start);
            return Ok(());
        };
        let len = s.kind.vectors() * self.dim;
        let c = &self.coefficients[s.offset..s.offset + len];
        eval_into(s.kind, s.t_start, s.h, c, t, out);
        Ok(())
    }

    /// The state at time `t`, allocated (see [`eval`](Self::eval)).
    pub fn at(&self, t: f64) -> Result<Vec<f64>, OdeError> {
        let mut out = vec![0.0; self.dim];
        self.eval(t, &mut out)?;
        Ok(out)
    }
}
