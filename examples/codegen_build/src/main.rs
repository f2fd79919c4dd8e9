//! Integrates the double pendulum whose equations `build.rs` generated (as
//! an ODE system through `GeneratedSystem`) and prints its joint angles.

mod generated {
    include!(concat!(env!("OUT_DIR"), "/double_pendulum.rs"));
}

use generated::DoublePendulumEquations;
use kane::codegen::GeneratedSystem;
use kane::ode::{Integrator, Output, Rk45, Rk45Options, Tolerances};

fn main() -> Result<(), kane::Error> {
    let mut system = GeneratedSystem::new(DoublePendulumEquations);
    let y0 = [0.8, -0.4, 0.0, 0.0];
    let options = Rk45Options {
        step: kane::ode::StepOptions {
            tol: Tolerances {
                rtol: 1e-10,
                atol: 1e-12.into(),
            },
            ..Rk45Options::default().step
        },
        ..Rk45Options::default()
    };
    let solution = Integrator::new().output(Output::Interval(0.5)).run(
        &mut system,
        &mut Rk45::new(4, options)?,
        0.0,
        &y0,
        5.0,
    )?;
    for (t, y) in solution.iter() {
        println!(
            "t = {t:4.1} s  shoulder {:+.6} rad  elbow {:+.6} rad",
            y[0], y[1]
        );
    }
    println!(
        "{} evaluations of the generated du/dt ({} operations each)",
        solution.stats.rhs_evaluations,
        DoublePendulumEquations::OPERATIONS
    );
    Ok(())
}
