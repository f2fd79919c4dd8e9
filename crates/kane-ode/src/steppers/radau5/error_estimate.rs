//! The error estimate of a Radau IIA attempt and Gustafsson's predictive
//! step-size factor.

use super::Radau5;
use crate::tableaux::radau5::E;
use crate::{OdeError, OdeSystem};

impl Radau5 {
    /// The scaled RMS norm of `self.err` with weights atol + rtol·max(|y|, |y_new|).
    fn error_norm(&self, y: &[f64]) -> f64 {
        self.weights.rms_error(y, &self.y_new, |i| self.err[i])
    }

    /// The norm of the error estimate (μ_real/h·I − J)⁻¹ (f(y) + (e·Z)/h) of
    /// the stages in Z (`y_new` formed). With `refine` (after a rejection)
    /// an estimate above 1 is refined once, as in Hairer's code: one more
    /// solve with f evaluated at y + err, which damps the stiff components.
    pub(super) fn estimate_error(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        refine: bool,
    ) -> Result<f64, OdeError> {
        let n = self.dim;
        for i in 0..n {
            let ze = (E[0] * self.z[i] + E[1] * self.z[n + i] + E[2] * self.z[2 * n + i]) / h;
            self.rhs_real[i] = ze;
            self.err[i] = self.f[i] + ze;
        }
        self.lu_real.solve(&mut self.err);
        let mut err_norm = self.error_norm(y);
        if refine && err_norm > 1.0 {
            for i in 0..n {
                self.y_stage[i] = y[i] + self.err[i];
            }
            sys.rhs(t, &self.y_stage, &mut self.f_stage)?;
            for i in 0..n {
                self.err[i] = self.f_stage[i] + self.rhs_real[i];
            }
            self.lu_real.solve(&mut self.err);
            err_norm = self.error_norm(y);
        }
        Ok(err_norm)
    }
}

/// Gustafsson's predictive step-size factor (before the safety factor).
pub(super) fn predict_factor(h_abs: f64, h_abs_old: f64, err: f64, err_old: f64) -> f64 {
    let multiplier = if h_abs_old == 0.0 || err == 0.0 || err_old == 0.0 {
        1.0
    } else {
        h_abs / h_abs_old * (err_old / err).powf(0.25)
    };
    multiplier.min(1.0) * err.powf(-0.25)
}
