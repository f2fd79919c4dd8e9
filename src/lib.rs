#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod error;
pub mod ode;

pub use error::{Error, InertiaDefect};
