//! What an integration records: the [`Output`] selection, the requested
//! output times, and their recording between steps.

use super::{OdeError, Solution, Stepper};

/// Which states an integration records in [`Solution::t`] / [`Solution::y`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    /// [`OdeError::TooManyOutputs`].
    Interval(f64),
    /// Only the final state (at `t_end`, or where the integration stopped).
    Final,
    /// MATLAB's `Refine` (`ode45`'s default output is `Refine(4)`): the
    /// initial state, then for every accepted step from t to t_new the
    /// `n − 1` interior points t + (k/n)(t_new − t), k = 1..n−1, from the
    /// dense output, and the state at t_new (after the post-step hook); a
    /// terminal event ends the rows with the interior points before it and
    /// the event point. `Refine(1)` is [`Output::Steps`]; `n ≥ 1`.
    Refine(usize),
}

impl Output {
    /// Largest number of output points [`Output::Interval`] may ask for
    /// (10^8: with the states, at least 1.6 GB of output).
    pub const MAX_INTERVAL_OUTPUTS: usize = 100_000_000;
}

/// Output points reserved up front, at most.
pub(crate) const RESERVE_OUTPUTS: usize = 1 << 16;

/// The requested output times, in the direction of integration.
pub(crate) enum OutputTimes<'a> {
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
    pub(crate) fn len(&self) -> usize {
        match self {
            OutputTimes::None => 0,
            OutputTimes::List(times) => times.len(),
            &OutputTimes::Grid { count, .. } => count,
        }
    }

    /// The k-th output time.
    pub(crate) fn get(&self, k: usize) -> Option<f64> {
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
pub(crate) fn output_times(
    output: &Output,
    t0: f64,
    t_end: f64,
    dir: f64,
) -> Result<OutputTimes<'_>, OdeError> {
    match output {
        Output::Steps | Output::Final => Ok(OutputTimes::None),
        &Output::Refine(n) => {
            if n == 0 {
                return Err(OdeError::InvalidStepSize {
                    name: "refine",
                    value: 0.0,
                });
            }
            Ok(OutputTimes::None)
        }
        Output::Times(times) => {
            for (index, &time) in times.iter().enumerate() {
                if !(time.is_finite() && (time - t0) * dir >= 0.0 && (time - t_end) * dir <= 0.0) {
                    return Err(OdeError::OutputTimeOutsideSpan {
                        index,
                        time,
                        t0,
                        t_end,
                    });
                }
                if index > 0 && (time - times[index - 1]) * dir <= 0.0 {
                    return Err(OdeError::OutputTimesNotMonotonic {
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
                return Err(OdeError::InvalidStepSize {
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
                return Err(OdeError::TooManyOutputs {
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

/// Records MATLAB's `Refine − 1` interior points of the step from `t_old` to
/// `t_new` strictly before `t_stop` (in the direction of integration).
pub(crate) fn record_refined<M: Stepper + ?Sized>(
    sol: &mut Solution,
    stepper: &M,
    refine: usize,
    t_old: f64,
    t_new: f64,
    t_stop: f64,
    tmp: &mut [f64],
) -> Result<(), OdeError> {
    let dir = if t_new >= t_old { 1.0 } else { -1.0 };
    for k in 1..refine {
        let tr = t_old + (t_new - t_old) * (k as f64 / refine as f64);
        if (tr - t_stop) * dir >= 0.0 {
            break;
        }
        stepper.dense_output(tr, tmp)?;
        sol.push(tr, tmp);
    }
    Ok(())
}

/// Records the requested output times as the integration passes them.
pub(crate) struct Recorder<'a> {
    times: OutputTimes<'a>,
    next: usize,
    dir: f64,
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(times: OutputTimes<'a>, dir: f64) -> Self {
        Self {
            times,
            next: 0,
            dir,
        }
    }

    /// Whether any output times were requested.
    pub(crate) fn has_times(&self) -> bool {
        self.times.len() > 0
    }

    /// Number of requested times (an upper bound on what is recorded).
    pub(crate) fn len(&self) -> usize {
        self.times.len()
    }

    /// Records every pending time up to `t_stop` (inclusive, in the direction
    /// of integration): `y_stop` at `t_stop` itself, the stepper's dense
    /// output before it (`tmp` is scratch of the state's length).
    /// Whether an output time lies strictly before `t_stop` (and is not yet
    /// recorded): recording through `t_stop` will then use the dense output.
    pub(crate) fn needs_dense_before(&self, t_stop: f64) -> bool {
        self.times
            .get(self.next)
            .is_some_and(|to| (to - t_stop) * self.dir < 0.0)
    }

    pub(crate) fn record_through<M: Stepper + ?Sized>(
        &mut self,
        sol: &mut Solution,
        stepper: &M,
        t_stop: f64,
        y_stop: &[f64],
        tmp: &mut [f64],
    ) -> Result<(), OdeError> {
        while let Some(to) = self.times.get(self.next)
            && (to - t_stop) * self.dir <= 0.0
        {
            if to == t_stop {
                sol.push(to, y_stop);
            } else {
                stepper.dense_output(to, tmp)?;
                sol.push(to, tmp);
            }
            self.next += 1;
        }
        Ok(())
    }
}
