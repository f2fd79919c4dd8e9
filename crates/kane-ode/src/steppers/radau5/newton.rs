//! The stages of one Radau IIA attempt: the Jacobian, the two iteration
//! matrices and their LU factors, the starting guess, and the simplified
//! Newton iteration on the transformed real and complex systems.

// The stage loops index several buffers with one component index.
#![allow(clippy::needless_range_loop)]

use nalgebra::Complex;

use super::{NEWTON_MAXITER, Radau5};
use crate::buffer::first_non_finite;
use crate::interpolant::{InterpolantKind, eval_into};
use crate::tableaux::radau5::{C, MU_COMPLEX, MU_REAL, T, TI};
use crate::{OdeError, OdeSystem, Stats};

/// How solving for the stages of an attempt ended.
pub(super) enum Stages {
    /// Newton converged in `iterations`, the last at contraction `rate`.
    Converged {
        /// Iterations used.
        iterations: usize,
        /// Last contraction rate (NaN after one iteration).
        rate: f64,
    },
    /// Newton did not converge, even with a Jacobian of the step's start.
    NotConverged,
    /// The named iteration matrix (`"real"` or `"complex"`) is singular.
    Singular(&'static str),
}

impl Radau5 {
    /// Evaluates the Jacobian at (t, y) (with f(t, y) in `self.f`); the LU
    /// factors no longer belong to it.
    pub(super) fn eval_jacobian(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
    ) -> Result<(), OdeError> {
        sys.jacobian(t, y, &self.f, &mut self.jac, &mut self.jac_work)?;
        stats.jacobian_evaluations += 1;
        self.jac_valid = true;
        self.jac_current = true;
        self.lu_valid = false;
        Ok(())
    }

    /// Forms and factors both iteration matrices for step size `h`; the
    /// name of the first singular one, if any.
    fn factor(&mut self, h: f64, stats: &mut Stats) -> Option<&'static str> {
        let n = self.dim;
        let mr = MU_REAL / h;
        let mc = MU_COMPLEX / h;
        {
            let a = self.lu_real.matrix_mut();
            for j in 0..n {
                for i in 0..n {
                    a[(i, j)] = -self.jac[j * n + i];
                }
                a[(j, j)] += mr;
            }
        }
        {
            let a = self.lu_complex.matrix_mut();
            for j in 0..n {
                for i in 0..n {
                    a[(i, j)] = Complex::new(-self.jac[j * n + i], 0.0);
                }
                a[(j, j)] += mc;
            }
        }
        stats.lu_decompositions += 2;
        self.lu_valid = false;
        if !self.lu_real.factor() {
            return Some("real");
        }
        if !self.lu_complex.factor() {
            return Some("complex");
        }
        self.lu_valid = true;
        None
    }

    /// The simplified Newton iteration for the stages from (t, y) with step
    /// h; Z holds the starting guess and receives the result. Returns
    /// (converged, iterations, last contraction rate).
    fn newton(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        t_new: f64,
    ) -> Result<(bool, usize, f64), OdeError> {
        let n = self.dim;
        let mr = MU_REAL / h;
        let mc = MU_COMPLEX / h;
        // W = (T⁻¹ ⊗ I) Z.
        for i in 0..n {
            let (z0, z1, z2) = (self.z[i], self.z[n + i], self.z[2 * n + i]);
            for k in 0..3 {
                self.w[k * n + i] = TI[k][0] * z0 + TI[k][1] * z1 + TI[k][2] * z2;
            }
        }
        let mut dw_norm_old = f64::NAN;
        let mut rate = f64::NAN;
        // The first iteration's factor (none under SciPy's test), kept as
        // the carried factor so that it grows at every attempt without a
        // measured rate (RADAU5's FACCON).
        let first_factor = self
            .newton_convergence
            .first_iteration_factor(self.contraction);
        if let Some(c0) = first_factor {
            self.contraction = c0;
        }
        let mut iterations = 0;
        for k in 0..NEWTON_MAXITER {
            iterations = k + 1;
            self.rhs_real.fill(0.0);
            self.rhs_complex.fill(Complex::new(0.0, 0.0));
            for s in 0..3 {
                for i in 0..n {
                    self.y_stage[i] = y[i] + self.z[s * n + i];
                }
                let ts = if s == 2 { t_new } else { t + C[s] * h };
                sys.rhs(ts, &self.y_stage, &mut self.f_stage)?;
                if first_non_finite(&self.f_stage).is_some() {
                    return Ok((false, iterations, rate));
                }
                let tc = Complex::new(TI[1][s], TI[2][s]);
                for i in 0..n {
                    let fs = self.f_stage[i];
                    self.rhs_real[i] += TI[0][s] * fs;
                    self.rhs_complex[i] += tc * fs;
                }
            }
            for i in 0..n {
                self.rhs_real[i] -= mr * self.w[i];
                self.rhs_complex[i] -= mc * Complex::new(self.w[n + i], self.w[2 * n + i]);
            }
            self.lu_real.solve(&mut self.rhs_real);
            self.lu_complex.solve(&mut self.rhs_complex);
            let mut sum = 0.0;
            for i in 0..n {
                let sc = self.scale[i];
                let (a, b) = (self.rhs_real[i] / sc, self.rhs_complex[i] / sc);
                sum += a * a + b.re * b.re + b.im * b.im;
            }
            let dw_norm = if n == 0 {
                0.0
            } else {
                (sum / (3 * n) as f64).sqrt()
            };
            if !dw_norm.is_finite() {
                return Ok((false, iterations, rate));
            }
            if dw_norm_old.is_finite() {
                rate = dw_norm / dw_norm_old;
                // Carried before the test, so that an iteration given up
                // for contracting too slowly leaves its factor to the retry
                // (RADAU5 sets FACCON before its DYTH test).
                if rate < 1.0 {
                    self.contraction = contraction_factor(rate);
                }
                let left = (NEWTON_MAXITER - k) as i32;
                if rate >= 1.0 || rate.powi(left) / (1.0 - rate) * dw_norm > self.newton_tol {
                    return Ok((false, iterations, rate));
                }
            }
            for i in 0..n {
                self.w[i] += self.rhs_real[i];
                self.w[n + i] += self.rhs_complex[i].re;
                self.w[2 * n + i] += self.rhs_complex[i].im;
                let (w0, w1, w2) = (self.w[i], self.w[n + i], self.w[2 * n + i]);
                for s in 0..3 {
                    self.z[s * n + i] = T[s][0] * w0 + T[s][1] * w1 + T[s][2] * w2;
                }
            }
            if dw_norm == 0.0
                || first_factor.is_some_and(|c0| k == 0 && c0 * dw_norm <= self.newton_tol)
                || (rate.is_finite() && contraction_factor(rate) * dw_norm < self.newton_tol)
            {
                return Ok((true, iterations, rate));
            }
            dw_norm_old = dw_norm;
        }
        Ok((false, iterations, rate))
    }

    /// The starting guess Z of the stages for step h from (t, y): the last
    /// step's collocation polynomial, extrapolated, if `extrapolate`, else
    /// zero.
    fn start_guess(&mut self, t: f64, y: &[f64], h: f64, extrapolate: bool) {
        let n = self.dim;
        if extrapolate {
            for s in 0..3 {
                let ts = t + C[s] * h;
                let zs = &mut self.z[s * n..(s + 1) * n];
                eval_into(
                    InterpolantKind::Radau5,
                    self.t_old,
                    self.h_last,
                    &self.cont,
                    ts,
                    zs,
                );
                for i in 0..n {
                    zs[i] -= y[i];
                }
            }
        } else {
            self.z.fill(0.0);
        }
    }

    /// Solves for the stages of the attempt from (t, y) with step h to
    /// `t_new`, into Z: the starting guess, the Jacobian (evaluated if none
    /// is valid) and the LU factors (formed if they belong to another h),
    /// Newton; if Newton fails with an older Jacobian, once more with a
    /// fresh one.
    pub(super) fn solve_stages(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
        h: f64,
        t_new: f64,
        stats: &mut Stats,
    ) -> Result<Stages, OdeError> {
        // Starting guess: the last step's collocation polynomial,
        // extrapolated (zero before the first step).
        self.start_guess(t, y, h, self.predict);
        for i in 0..self.dim {
            self.scale[i] = self.weights.atol[i] + self.weights.rtol * y[i].abs();
        }
        loop {
            if !self.jac_valid {
                self.eval_jacobian(sys, t, y, stats)?;
            }
            if !self.lu_valid
                && let Some(which) = self.factor(h, stats)
            {
                return Ok(Stages::Singular(which));
            }
            let (converged, iterations, rate) = self.newton(sys, t, y, h, t_new)?;
            if converged {
                return Ok(Stages::Converged { iterations, rate });
            }
            if self.jac_current {
                return Ok(Stages::NotConverged);
            }
            self.eval_jacobian(sys, t, y, stats)?;
            // A fresh start from the same guess.
            self.start_guess(t, y, h, self.h_last != 0.0);
        }
    }
}

/// θ/(1 − θ) for a contraction rate θ < 1: the error an iteration
/// contracting by θ leaves, per unit of its last correction (the sum of the
/// geometric series of the corrections still to come).
fn contraction_factor(rate: f64) -> f64 {
    rate / (1.0 - rate)
}

#[cfg(test)]
mod tests {
    use super::contraction_factor;

    #[test]
    fn the_contraction_factor_sums_the_corrections_to_come() {
        assert_eq!(contraction_factor(0.5), 1.0);
        assert_eq!(contraction_factor(0.75), 3.0);
        assert_eq!(contraction_factor(0.0), 0.0);
        // θ + θ² + ... to many terms.
        let theta: f64 = 0.3;
        let series: f64 = (1..200).map(|k| theta.powi(k)).sum();
        assert!((contraction_factor(theta) - series).abs() < 1e-15);
    }
}
