//! Radau5 on Robertson's kinetics over [0, 1e11] (atol 1e-10, rtol 1e-4 to
//! 1e-10) with two Jacobians: the default finite differences of
//! `OdeSystem::jacobian` (`finite_difference_jacobian`, Salane's adaptive
//! increments as SciPy's `num_jac`) and the analytic one. Prints the
//! counts; compare with `scripts/robertson_radau_scipy.py` (SciPy's `Radau`
//! with its own finite differences). tests/ode_radau5_fd.rs checks them.
//!
//! `cargo run --release -p kane-ode --example robertson_fd_jacobian`

use kane_ode::{
    Integrator, OdeError, OdeSystem, Output, Radau5, Radau5Options, Tolerances,
    finite_difference_jacobian,
};

/// Robertson's system, with the analytic Jacobian or the default one, and
/// a count of every evaluation of f (the driver's count excludes those of
/// a finite-difference Jacobian).
struct Robertson {
    analytic: bool,
    evaluations: usize,
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }

    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), OdeError> {
        self.evaluations += 1;
        d[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        d[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
        d[2] = 3e7 * y[1] * y[1];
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
        if !self.analytic {
            return finite_difference_jacobian(self, t, y, f, jac, work);
        }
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
}

fn main() -> Result<(), OdeError> {
    let atol = 1e-10;
    println!("rtol   jacobian  steps rejected  rhs  jac-rhs  jacobians  LUs  y2(1e11)");
    for k in 4..=10 {
        let rtol = 10f64.powi(-k);
        for (analytic, name) in [(false, "default"), (true, "analytic")] {
            let mut sys = Robertson {
                analytic,
                evaluations: 0,
            };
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
                sys.evaluations - s.rhs_evaluations,
                s.jacobian_evaluations,
                s.lu_decompositions,
                sol.y_final[1]
            );
        }
    }
    Ok(())
}
