//! Radau5 on Robertson's kinetics over [0, 1e11] (atol 1e-10, rtol 1e-4 to
//! 1e-10) with three Jacobians: the default forward differences of
//! `OdeSystem::jacobian`, the analytic one, and a prototype of SciPy's
//! `num_jac` (issue 20, point 11) written as an override of
//! `OdeSystem::jacobian`: each column's increment is `factor_j ·
//! max(atol_j, |y_j|)` signed as f_j, the factor is kept from call to call,
//! a difference that is mostly round-off is retried with a ten times larger
//! factor, and the factor is raised or lowered after each call from the size
//! of the difference. Prints the counts; compare with
//! `scripts/robertson_radau_scipy.py` (SciPy's `Radau` with its own finite
//! differences).
//!
//! `cargo run --release -p kane-ode --example robertson_fd_jacobian`

use kane_ode::{
    FnSystem, Integrator, OdeError, OdeSystem, Output, Radau5, Radau5Options, Tolerances,
    finite_difference_jacobian,
};

const EPS: f64 = f64::EPSILON;

fn robertson(y: &[f64], d: &mut [f64]) {
    d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    d[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
    d[2] = 3e7 * y[1] * y[1];
}

#[derive(Clone, Copy, PartialEq)]
enum Jacobian {
    Default,
    NumJac,
    Analytic,
}

/// Robertson's system with the chosen Jacobian and the state of `num_jac`.
struct Robertson {
    jacobian: Jacobian,
    /// `num_jac`'s per-column factor, kept across calls (√eps at first).
    factor: Vec<f64>,
    /// Its threshold, SciPy's `atol`.
    threshold: Vec<f64>,
    /// Evaluations spent on Jacobians (not counted by the driver).
    jacobian_rhs: usize,
    yp: Vec<f64>,
    fp: Vec<f64>,
    fp2: Vec<f64>,
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }

    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        robertson(y, d);
        Ok(())
    }

    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        match self.jacobian {
            Jacobian::Default => {
                self.jacobian_rhs += 3;
                let mut sys = FnSystem::new(3, |_t: f64, y: &[f64], d: &mut [f64]| robertson(y, d));
                finite_difference_jacobian(&mut sys, t, y, f, jac, work)
            }
            Jacobian::Analytic => {
                let j = [
                    [-0.04, 1e4 * y[2], 1e4 * y[1]],
                    [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
                    [0.0, 6e7 * y[1], 0.0],
                ];
                for (c, col) in jac.chunks_mut(3).enumerate() {
                    for (r, v) in col.iter_mut().enumerate() {
                        *v = j[r][c];
                    }
                }
                Ok(())
            }
            Jacobian::NumJac => {
                self.num_jac(y, f, jac);
                Ok(())
            }
        }
    }
}

/// The component of largest |a_i − f_i| and that difference.
fn max_diff(a: &[f64], f: &[f64]) -> (usize, f64) {
    let mut best = (0, 0.0f64);
    for (i, (a, f)) in a.iter().zip(f).enumerate() {
        let d = (a - f).abs();
        if d > best.1 {
            best = (i, d);
        }
    }
    best
}

impl Robertson {
    fn new(jacobian: Jacobian, atol: f64) -> Self {
        Self {
            jacobian,
            factor: vec![EPS.sqrt(); 3],
            threshold: vec![atol; 3],
            jacobian_rhs: 0,
            yp: vec![0.0; 3],
            fp: vec![0.0; 3],
            fp2: vec![0.0; 3],
        }
    }

    /// SciPy's `num_jac` (`scipy/integrate/_ivp/common.py`, dense case),
    /// one column at a time.
    fn num_jac(&mut self, y: &[f64], f: &[f64], jac: &mut [f64]) {
        let n = y.len();
        let (reject, small, big) = (EPS.powf(0.875), EPS.powf(0.75), EPS.powf(0.25));
        self.yp.copy_from_slice(y);
        for j in 0..n {
            let sign = if f[j] >= 0.0 { 1.0 } else { -1.0 };
            let y_scale = sign * self.threshold[j].max(y[j].abs());
            let mut h = (y[j] + self.factor[j] * y_scale) - y[j];
            while h == 0.0 {
                self.factor[j] *= 10.0;
                h = (y[j] + self.factor[j] * y_scale) - y[j];
            }
            self.yp[j] = y[j] + h;
            robertson(&self.yp, &mut self.fp);
            self.jacobian_rhs += 1;
            let (imax, mut diff) = max_diff(&self.fp, f);
            let mut scale = f[imax].abs().max(self.fp[imax].abs());
            if diff < reject * scale {
                // Mostly round-off: try a ten times larger increment.
                let factor = 10.0 * self.factor[j];
                let h_new = (y[j] + factor * y_scale) - y[j];
                self.yp[j] = y[j] + h_new;
                robertson(&self.yp, &mut self.fp2);
                self.jacobian_rhs += 1;
                let (i2, diff2) = max_diff(&self.fp2, f);
                let scale2 = f[i2].abs().max(self.fp2[i2].abs());
                if diff * scale2 < diff2 * scale {
                    self.factor[j] = factor;
                    h = h_new;
                    self.fp.copy_from_slice(&self.fp2);
                    (diff, scale) = (diff2, scale2);
                }
            }
            for i in 0..n {
                jac[j * n + i] = (self.fp[i] - f[i]) / h;
            }
            self.yp[j] = y[j];
            if diff < small * scale {
                self.factor[j] *= 10.0;
            }
            if diff > big * scale {
                self.factor[j] *= 0.1;
            }
            self.factor[j] = self.factor[j].max(1e3 * EPS);
        }
    }
}

fn main() -> Result<(), OdeError> {
    let atol = 1e-10;
    println!("rtol   jacobian  steps rejected  rhs  jac-rhs  jacobians  LUs  y2(1e11)");
    for k in 4..=10 {
        let rtol = 10f64.powi(-k);
        for (jacobian, name) in [
            (Jacobian::Default, "default"),
            (Jacobian::NumJac, "num_jac"),
            (Jacobian::Analytic, "analytic"),
        ] {
            let mut sys = Robertson::new(jacobian, atol);
            let tol = Tolerances {
                rtol,
                atol: atol.into(),
            };
            let mut stepper = Radau5::new(3, Radau5Options::with_tol(tol))?;
            let sol = Integrator::new().output(Output::Final).run(
                &mut sys,
                &mut stepper,
                0.0,
                &[1.0, 0.0, 0.0],
                1e11,
            )?;
            let s = sol.stats;
            println!(
                "1e-{k:<3} {name:9} {:5} {:8} {:5} {:7} {:9} {:5}  {:.6e}",
                s.accepted_steps,
                s.rejected_steps,
                s.rhs_evaluations,
                sys.jacobian_rhs,
                s.jacobian_evaluations,
                s.lu_decompositions,
                sol.y_final[1]
            );
        }
    }
    Ok(())
}
