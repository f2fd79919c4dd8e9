//! The steppers, one file (or folder) each: the adaptive loop shared by the
//! explicit embedded pairs (`erk.rs`) and their stage sums (`combine.rs`),
//! Dormand–Prince 5(4) and 8(5,3),
//! MATLAB's `ode45` profile, the classical RK4, and the implicit Radau IIA.
//! Their coefficients are in [`tableaux`](crate::tableaux).

mod combine;
pub(crate) mod dop853;
pub(crate) mod dopri5;
mod erk;
pub(crate) mod ode45;
pub(crate) mod radau5;
pub(crate) mod rk4;
