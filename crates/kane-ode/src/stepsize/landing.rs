//! Landing the last step exactly on `t_end`.

/// How an adaptive stepper shortens or stretches its steps near `t_end` so
/// that the last one ends exactly there. With `h` the controller's step and
/// `r = t_end − t` what remains:
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Landing {
    /// `|r| ≤ 1.1 |h|`: one step to `t_end`; `|r| < 2 |h|`: two halves of
    /// `r`, so that no sliver step is taken; otherwise `h` (the default).
    #[default]
    StretchOrSplit,
    /// `|r| ≤ |h|`: one step to `t_end`, otherwise `h` (SciPy's `solve_ivp`,
    /// which clips the step at the bound).
    Clip,
    /// `|r| ≤ factor · |h|` (factor ≥ 1): one step to `t_end`, otherwise `h`
    /// (Hairer's codes use 1.01, MATLAB's `ode45` 1.1).
    Stretch {
        /// Largest stretch of the controller's step, at least 1.
        factor: f64,
    },
}

impl Landing {
    /// The step `(h, t_new)` to take from `t` with the controller's signed
    /// step `h`, where `r = t_end − t` remains (`t_new = t_end` exactly on
    /// the last step).
    #[inline]
    pub(crate) fn apply(self, t: f64, t_end: f64, r: f64, h: f64) -> (f64, f64) {
        match self {
            Landing::StretchOrSplit => {
                if r.abs() <= 1.1 * h.abs() {
                    (r, t_end)
                } else if r.abs() < 2.0 * h.abs() {
                    (0.5 * r, t + 0.5 * r)
                } else {
                    (h, t + h)
                }
            }
            Landing::Clip => {
                if r.abs() <= h.abs() {
                    (r, t_end)
                } else {
                    (h, t + h)
                }
            }
            Landing::Stretch { factor } => {
                if r.abs() <= factor * h.abs() {
                    (r, t_end)
                } else {
                    (h, t + h)
                }
            }
        }
    }

    /// The stretch factor if it is unusable (not finite, or below 1).
    pub(crate) fn invalid_factor(self) -> Option<f64> {
        match self {
            Landing::Stretch { factor } if !(factor.is_finite() && factor >= 1.0) => Some(factor),
            _ => None,
        }
    }
}
