//! The spatial algebra lives in [`crate::math::spatial`]; this path is kept
//! for the crate's older imports.

pub(crate) use crate::math::spatial::*;
