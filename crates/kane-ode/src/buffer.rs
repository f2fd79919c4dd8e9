//! Allocation of stepper buffers and finiteness checks shared by the
//! steppers.

use super::{OdeError, OdeSystem};

/// Evaluates f and reports the first non-finite component.
#[inline]
pub(crate) fn eval_checked(
    sys: &mut dyn OdeSystem,
    t: f64,
    y: &[f64],
    dydt: &mut [f64],
) -> Result<Option<(usize, f64)>, OdeError> {
    sys.rhs(t, y, dydt)?;
    Ok(first_non_finite(dydt))
}

/// A zero vector of `factor · dim` entries, or [`OdeError::DimensionTooLarge`]
/// if that size overflows or cannot be allocated (instead of a panic or an
/// abort).
pub(crate) fn zeros(what: &'static str, dim: usize, factor: usize) -> Result<Vec<f64>, OdeError> {
    let err = || OdeError::DimensionTooLarge { what, dim };
    let len = dim.checked_mul(factor).ok_or_else(err)?;
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| err())?;
    v.resize(len, 0.0);
    Ok(v)
}

/// Index and value of the first NaN or infinite entry.
#[inline]
pub(crate) fn first_non_finite(v: &[f64]) -> Option<(usize, f64)> {
    // One branch-free pass answers the common case; the
    // search for the first bad entry runs only when there is one.
    if all_finite(v) {
        return None;
    }
    v.iter().position(|x| !x.is_finite()).map(|i| (i, v[i]))
}

/// Whether every entry is finite, in one branch-free pass.
#[inline]
pub(crate) fn all_finite(v: &[f64]) -> bool {
    // x·0 is ±0 for a finite x and NaN for ±∞ or NaN, so the sum is zero
    // exactly when every entry is finite (two instructions an entry).
    v.iter().fold(0.0, |acc, &x| acc + x * 0.0) == 0.0
}

/// [`OdeError::StateLength`] unless `found == expected`.
#[inline]
pub(crate) fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), OdeError> {
    if found != expected {
        return Err(OdeError::StateLength {
            what,
            expected,
            found,
        });
    }
    Ok(())
}
