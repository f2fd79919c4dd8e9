//! Every bad input and failure mode gives a typed error (no panic, no endless
//! loop).

use kane::Error;
use kane::ode::{
    AbsTol, Event, FnSystem, Integrator, OdeError, OdeSystem, Output, PiController, PostStep, Rk4,
    Rk4Step, Rk45, Rk45Options, Stats, StepOptions, Stepper, Tolerances,
};

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn with_tol(rtol: f64, atol: AbsTol) -> Result<Rk45, OdeError> {
    Rk45::new(2, Rk45Options::with_tol(Tolerances { rtol, atol }))
}

mod options;
mod output;
mod passthrough_and_limits;
mod states_and_steps;
