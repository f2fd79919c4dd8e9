//! Pluggable ODE integration for first-order systems y' = f(t, y).
//!
//! The layer knows nothing about multibody models (its errors are its own,
//! [`OdeError`]; a system's failure travels inside [`OdeError::System`]). It
//! is organized by concern:
//!
//! * [`OdeSystem`] (`system.rs`): the right-hand side, written into a
//!   caller's buffer so that no call allocates. States are slices
//!   (`&[f64]`), so `Vec<f64>`, `nalgebra::DVector::as_slice` and
//!   `nalgebra::SVector::as_slice` all work.
//! * [`Stepper`] (`stepper.rs`): one method (`step`) advances the state by
//!   one accepted step; optional methods give dense output and react to a
//!   modified state. The trait is object safe (`Box<dyn Stepper>`).
//! * Step-size control shared by the adaptive steppers (`stepsize/`:
//!   [`Tolerances`] and the error norm, [`StepOptions`] (tolerances and step
//!   bounds, the one options struct every adaptive stepper's options hold),
//!   the [`PiController`], the initial step, the [`Landing`] on `t_end`),
//!   Butcher tableaux as typed data ([`Tableau`]; the coefficients of each
//!   method in its own file of [`tableaux`]), and the adaptive explicit
//!   Runge–Kutta loop (`steppers/erk.rs`): a new embedded pair is its
//!   tableau plus its error estimate and dense output.
//! * The steppers (`steppers/`, one file or folder each): [`Dopri5`] (Dormand–Prince 5(4), FSAL, PI control,
//!   DOPRI5 dense output; also known as [`Rk45`]), [`Dop853`] (Hairer's
//!   8(5,3) pair with its seventh-order dense output), [`Ode45`] (the same
//!   pair as Dopri5 with MATLAB's `ode45` step control and `ntrp45` output)
//!   and [`Rk4`] (classical fourth order, fixed step), all explicit; and
//!   the implicit [`Radau5`] (Radau IIA of order 5, for stiff systems,
//!   with the Jacobian of [`OdeSystem::jacobian`]).
//! * [`Integrator`] (`integrator.rs`): the driver used with every stepper.
//!   It validates the input, runs the step loop and a post-step hook
//!   ([`PostStep`]), and hands each step to the output recorder
//!   (`output.rs`: [`Output`]: every step, requested times, a uniform
//!   interval, or only the final state) and to the events (`events.rs`:
//!   [`Event`], located on the dense output), and counts [`Stats`].
//! * [`Solution`] (`solution.rs`): the recorded output, the final state, the
//!   events hit, the reason the integration ended ([`Termination`]), and on
//!   request the whole continuous solution ([`DenseOutput`]).
//!
//! Integration backwards in time (`t_end < t0`) works everywhere.
//!
//! # Example
//!
//! Integrate y' = -y from y(0) = 1 to t = 2 with the default tolerances
//! (rtol = 1e-3, atol = 1e-6) and compare with the exact solution e^{-t}:
//!
//! ```
//! use kane_ode::{FnSystem, Integrator, Output, Rk45, Rk45Options};
//!
//! let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = -y[0]);
//! let mut stepper = Rk45::new(1, Rk45Options::default())?;
//! let sol = Integrator::new()
//!     .output(Output::Times(vec![0.5, 1.0, 2.0]))
//!     .run(&mut sys, &mut stepper, 0.0, &[1.0], 2.0)?;
//! assert_eq!(sol.t, [0.5, 1.0, 2.0]);
//! for (t, y) in sol.iter() {
//!     // rtol = 1e-3 controls the local error per step; on this contractive
//!     // problem the global error stays at the same order.
//!     assert!((y[0] - (-t).exp()).abs() < 1e-3 * (-t).exp());
//! }
//! assert_eq!(sol.t_final, 2.0);
//! # Ok::<(), kane_ode::OdeError>(())
//! ```
//!
//! A stepper chosen at run time, as a trait object:
//!
//! ```
//! use kane_ode::{Dopri5, Dopri5Options, FnSystem, Integrator, Output, Rk4, Rk4Step, Stepper};
//!
//! let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], dydt: &mut [f64]| dydt[0] = -y[0]);
//! let fixed = true;
//! let mut stepper: Box<dyn Stepper> = if fixed {
//!     Box::new(Rk4::new(1, Rk4Step::Steps(100))?)
//! } else {
//!     Box::new(Dopri5::new(1, Dopri5Options::default())?)
//! };
//! let sol = Integrator::new()
//!     .output(Output::Final)
//!     .run(&mut sys, &mut stepper, 0.0, &[1.0], 1.0)?;
//! assert!((sol.y_final[0] - (-1f64).exp()).abs() < 1e-8);
//! # Ok::<(), kane_ode::OdeError>(())
//! ```

#![warn(missing_docs)]

/// The README's example, compiled and run as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

mod buffer;
mod dense_lu;
mod deprecated;
mod error;
mod events;
mod integrator;
mod interpolant;
mod num_jac;
mod output;
mod post_step;
mod solution;
mod stepper;
mod steppers;
mod stepsize;
mod system;
mod tableau;
pub mod tableaux;

pub use buffer::all_finite;
pub use error::{OdeError, SystemError};
pub use events::{Direction, Event, EventHit};
pub use integrator::Integrator;
pub use interpolant::{Interpolant, InterpolantKind};
pub use num_jac::{
    finite_difference_jacobian, finite_difference_work_len, init_finite_difference_work,
};
pub use output::Output;
pub use post_step::PostStep;
pub use solution::{DenseOutput, Solution, Termination};
pub use stepper::{Stats, Stepper};
pub use steppers::dop853::{Dop853, Dop853Options};
pub use steppers::dopri5::{Dopri5, Dopri5Options, Rk45, Rk45Options};
pub use steppers::ode45::{Ode45, Ode45Options};
pub use steppers::radau5::{JacobianRefresh, NewtonConvergence, Radau5, Radau5Options};
pub use steppers::rk4::{Rk4, Rk4Step};
pub use stepsize::{AbsTol, Landing, PiController, StepOptions, Tolerances};
pub use system::{FnSystem, OdeSystem};
pub use tableau::Tableau;

// The paths of the items before each had one (`kane::ode::dopri5::A`,
// `kane::ode::rk45::Rk45`, `kane::ode::control::Tolerances`, ...), kept as
// deprecated aliases.
#[allow(deprecated)]
pub use deprecated::{control, dop853, dopri5, ode45, radau5, rk45};
