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

/// Whether every entry of `v` is finite (no NaN, no ±∞), in one
/// branch-free pass: the common case of input checks, which can then
/// search for the first bad entry only when there is one.
///
/// ```
/// use kane_ode::all_finite;
/// assert!(all_finite(&[1.0, -0.0, f64::MAX, f64::MIN_POSITIVE]));
/// assert!(!all_finite(&[1.0, f64::NEG_INFINITY]));
/// assert!(!all_finite(&[f64::NAN; 20]));
/// assert!(all_finite(&[]));
/// ```
#[inline]
pub fn all_finite(v: &[f64]) -> bool {
    // x·0 is ±0 for a finite x and NaN for ±∞ or NaN, so a sum of them is
    // zero exactly when every entry is finite, in whatever order it is
    // added: eight independent sums (vector registers) run at the speed of
    // the loads, where one chain would wait on each addition's latency.
    let chunks = v.chunks_exact(8);
    let tail = chunks.remainder().iter().fold(0.0, |acc, &x| acc + x * 0.0);
    let mut lanes = [0.0f64; 8];
    for chunk in chunks {
        for (lane, &x) in lanes.iter_mut().zip(chunk) {
            *lane += x * 0.0;
        }
    }
    lanes.iter().sum::<f64>() + tail == 0.0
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
