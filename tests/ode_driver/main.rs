//! The driver: output modes, dense output, step landing, initial-step
//! probe, NaN handling, post-step hook, events, backward integration and
//! nalgebra states.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision)]

use std::cell::RefCell;

use kane::ode::{
    Direction, Event, FnSystem, Integrator, Output, PostStep, Rk4, Rk4Step, Rk45, Rk45Options,
    StepOptions, Termination, Tolerances,
};

fn rk45(dim: usize, rtol: f64, atol: f64) -> Rk45 {
    let opts = Rk45Options::with_tol(Tolerances {
        rtol,
        atol: atol.into(),
    });
    Rk45::new(dim, opts).unwrap()
}

fn decay() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0])
}

fn oscillator() -> FnSystem<impl FnMut(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
        d[0] = y[1];
        d[1] = -y[0];
    })
}

mod backward_and_state_types;
mod deferred_dense;
mod end_rules;
mod events_and_hooks;
mod last_step;
mod output;
mod projected_hooks;
