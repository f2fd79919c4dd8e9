//! The coefficients of the steppers, as published and as typed data: one
//! file per method, so that a method's numbers are in one place and its
//! stepper holds only the algorithm.
//!
//! * [`dopri5`]: Dormand–Prince 5(4) (of [`Dopri5`](crate::Dopri5) and
//!   [`Ode45`](crate::Ode45)), with Hairer's dense output;
//! * [`dop853`]: Dormand–Prince 8(5,3) (of [`Dop853`](crate::Dop853)), with
//!   its three dense-output stages;
//! * [`ntrp45`]: MATLAB's `ntrp45` dense output of [`Ode45`](crate::Ode45);
//! * [`radau5`]: Radau IIA of order 5 (of [`Radau5`](crate::Radau5)).
//!
//! The explicit tableaux are [`Tableau`](crate::Tableau) values, whose
//! order conditions `tests/ode_tableau.rs` checks.

pub mod dop853;
pub mod dopri5;
pub mod ntrp45;
pub mod radau5;
