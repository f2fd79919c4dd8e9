//! Van der Pol with μ = 1000 and its analytic Jacobian, for the Radau5
//! tests (shared by `ode_radau5.rs`, `ode_radau5_refresh.rs` and
//! `mutation_findings.rs`).
#![allow(dead_code)] // not every test binary uses every item

use kane::ode::{OdeError, OdeSystem};

pub const MU: f64 = 1000.0;

/// Van der Pol in Hairer & Wanner's scaled form (*Solving ODEs II*,
/// eq. IV.1.5', ε = 1/μ = 1e-3): y0' = y1, y1' = μ((1 − y0²) y1 − y0), with
/// its analytic Jacobian. The relaxation period is ≈ 3 − 2 ln 2 ≈ 1.61 in
/// these units, so [0, 20] holds about twelve periods, each with two fast
/// jumps; the Jacobian's eigenvalues reach −3μ. Records the time of every
/// Jacobian evaluation.
#[derive(Default)]
pub struct VanDerPol {
    pub jacobian_times: Vec<f64>,
}

/// The right-hand side alone (for `FnSystem`, which differences it).
pub fn vdp_rhs(_t: f64, y: &[f64], d: &mut [f64]) {
    d[0] = y[1];
    d[1] = MU * ((1.0 - y[0] * y[0]) * y[1] - y[0]);
}

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        vdp_rhs(t, y, d);
        Ok(())
    }
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        _f: &[f64],
        jac: &mut [f64],
        _work: &mut [f64],
    ) -> Result<(), OdeError> {
        self.jacobian_times.push(t);
        // Column-major: (∂f0/∂y0, ∂f1/∂y0, ∂f0/∂y1, ∂f1/∂y1).
        jac.copy_from_slice(&[
            0.0,
            MU * (-2.0 * y[0] * y[1] - 1.0),
            1.0,
            MU * (1.0 - y[0] * y[0]),
        ]);
        Ok(())
    }
}
