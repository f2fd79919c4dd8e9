//! The PI step-size controller of Hairer's DOPRI5 and DOP853.

use crate::OdeError;

/// Parameters of the PI step-size controller (Hairer, Nørsett & Wanner,
/// *Solving ODEs I*, §II.4, and the codes `dopri5.f`, `dop853.f`).
///
/// After a step of size h with error norm ‖err‖_n (and ‖err‖_{n−1} of the
/// previous accepted step), the next step is
///
/// h_new = h · clamp( safety · ‖err‖_n^{−α} · ‖err‖_{n−1}^{β}, fac_min, fac_max ),
///
/// with α = 1/(q+1) − w·β for an error estimate of order q (DOPRI5: α = 1/5 −
/// 0.75 β; DOP853: α = 1/8 − 0.2 β), and after a rejection the step is not
/// allowed to grow on the next accepted step. A rejected step is retried with
/// h · max(safety · ‖err‖^{−α}, fac_min). Defaults are DOPRI5's: safety 0.9,
/// fac_min 0.2, fac_max 10, β = 0.04; β = 0 gives the classical I
/// controller (SciPy's `RK45` and `DOP853`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PiController {
    /// Safety factor in (0, 1] (default 0.9).
    pub safety: f64,
    /// Smallest step-size ratio h_new/h, in (0, 1] (default 0.2).
    pub fac_min: f64,
    /// Largest step-size ratio h_new/h, at least 1 (default 10).
    pub fac_max: f64,
    /// Weight β of the previous error, in [0, 0.2) (default 0.04; 0 gives the
    /// classical I controller).
    pub beta: f64,
}

impl Default for PiController {
    fn default() -> Self {
        Self {
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }
}

impl PiController {
    /// Checks the parameters' ranges.
    pub(crate) fn validate(&self) -> Result<(), OdeError> {
        let bad = |name, value, reason| {
            Err(OdeError::InvalidController {
                name,
                value,
                reason,
            })
        };
        let PiController {
            safety,
            fac_min,
            fac_max,
            beta,
        } = *self;
        if !(safety > 0.0 && safety <= 1.0) {
            return bad("safety", safety, "must lie in (0, 1]");
        }
        if !(fac_min > 0.0 && fac_min <= 1.0) {
            return bad("fac_min", fac_min, "must lie in (0, 1]");
        }
        if !(fac_max.is_finite() && fac_max >= 1.0) {
            return bad("fac_max", fac_max, "must be finite and at least 1");
        }
        if !(0.0..0.2).contains(&beta) {
            return bad("beta", beta, "must lie in [0, 0.2)");
        }
        Ok(())
    }
}

/// Hairer's initial value of the remembered error (`facold = 1e-4`).
const ERR_OLD_START: f64 = 1e-4;

/// The controller with its memory, for a method whose error estimate has
/// exponent `1/(q+1)` and whose β weight is `w` (α = 1/(q+1) − w β).
#[derive(Debug, Clone)]
pub(crate) struct PiState {
    params: PiController,
    /// α.
    expo: f64,
    /// ‖err‖^β of the last accepted step.
    err_old_beta: f64,
    /// Whether the last attempt was rejected (the next accepted step may not
    /// grow).
    last_rejected: bool,
}

impl PiState {
    pub(crate) fn new(params: PiController, error_exponent: f64, beta_weight: f64) -> Self {
        Self {
            params,
            expo: error_exponent - beta_weight * params.beta,
            err_old_beta: ERR_OLD_START.powf(params.beta),
            last_rejected: false,
        }
    }

    /// Forgets the history (a new integration).
    pub(crate) fn reset(&mut self) {
        self.err_old_beta = ERR_OLD_START.powf(self.params.beta);
        self.last_rejected = false;
    }

    /// The signed next step after accepting a step of signed size `h` with
    /// error norm `err` (≤ 1), capped at `h_max`.
    #[inline]
    pub(crate) fn accept(&mut self, h: f64, err: f64, h_max: f64) -> f64 {
        let PiController {
            safety,
            fac_min,
            fac_max,
            beta,
        } = self.params;
        let fac11 = err.powf(self.expo);
        // fac = h / h_new.
        let fac = (fac11 / self.err_old_beta / safety).clamp(1.0 / fac_max, 1.0 / fac_min);
        let mut h_new = (h / fac).abs();
        if self.last_rejected {
            h_new = h_new.min(h.abs());
        }
        // x^0 = 1 for every x (C99 F.9.4.4): skip the pow call of the plain
        // I controller (β = 0, SciPy's).
        self.err_old_beta = if beta == 0.0 {
            1.0
        } else {
            err.max(ERR_OLD_START).powf(beta)
        };
        self.last_rejected = false;
        h.signum() * h_new.min(h_max)
    }

    /// The signed step to retry with after rejecting a step of signed size
    /// `h` with error norm `err` (> 1).
    #[inline]
    pub(crate) fn reject(&mut self, h: f64, err: f64) -> f64 {
        let fac11 = err.powf(self.expo);
        self.last_rejected = true;
        h / (fac11 / self.params.safety).min(1.0 / self.params.fac_min)
    }

    /// The signed step to retry with after a trial that produced NaN or
    /// infinity: a quarter of `h`.
    #[inline]
    pub(crate) fn reject_non_finite(&mut self, h: f64) -> f64 {
        self.last_rejected = true;
        h * NON_FINITE_SHRINK
    }
}

/// Step-size factor applied after a trial step produced NaN or infinity.
pub(crate) const NON_FINITE_SHRINK: f64 = 0.25;
