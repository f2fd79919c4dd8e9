//! Hairer's initial step size.

use super::Weights;
use crate::{OdeError, OdeSystem, buffer::eval_checked};

/// Consecutive trial probes with a non-finite derivative tolerated before
/// giving up.
pub(crate) const MAX_NON_FINITE_RETRIES: usize = 12;

/// Hairer's initial step (*Solving ODEs I*, §II.4, the code `hinit`; also
/// SciPy's `select_initial_step`), unsigned: h₀ = 0.01 ‖y₀‖/‖f₀‖ (10⁻⁶ if
/// either norm is below 10⁻⁵), one explicit Euler probe to estimate the
/// second derivative ‖f'‖ = ‖f(t₀ + h₀, y₀ + h₀ f₀) − f₀‖/h₀, then
/// h = min(100 h₀, (0.01/max(‖f₀‖, ‖f'‖))^{exponent}) with `exponent` =
/// 1/(q+1) for an error estimate of order q. The probe and the result are
/// kept inside the span and under `h_max`; a non-finite probe derivative
/// shrinks h₀ by 4 (at most 12 times). A given `h_init` is only capped.
///
/// `f0` holds f(t₀, y₀); `f1` and `y1` are scratch of the state's length.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hairer_initial_step(
    sys: &mut dyn OdeSystem,
    weights: &Weights,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    f0: &[f64],
    f1: &mut [f64],
    y1: &mut [f64],
    h_init: Option<f64>,
    h_max: f64,
    exponent: f64,
) -> Result<f64, OdeError> {
    // Keep the probe, and the step, inside the span and under h_max.
    let cap = h_max.min((t_end - t0).abs());
    if let Some(h) = h_init {
        return Ok(h.min(cap));
    }
    let n = y0.len();
    let dir = if t_end >= t0 { 1.0 } else { -1.0 };
    let d0 = weights.rms_norm(y0, y0);
    let d1 = weights.rms_norm(f0, y0);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(cap);
    // Explicit Euler probe; a non-finite probe derivative shrinks h0.
    let mut tries = 0;
    loop {
        for ((ys, y), f) in y1.iter_mut().zip(y0).zip(f0) {
            *ys = y + dir * h0 * f;
        }
        let t1 = t0 + dir * h0;
        match eval_checked(sys, t1, y1, f1)? {
            None => break,
            Some((index, value)) => {
                tries += 1;
                if tries >= MAX_NON_FINITE_RETRIES {
                    return Err(OdeError::NonFiniteDerivative {
                        t: t1,
                        index,
                        value,
                    });
                }
                h0 *= super::controller::NON_FINITE_SHRINK;
            }
        }
    }
    let mut s = 0.0;
    for i in 0..n {
        let r = (f1[i] - f0[i]) / (weights.atol[i] + weights.rtol * y0[i].abs());
        s += r * r;
    }
    let d2 = if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt() / h0
    };
    let dmax = d1.max(d2);
    let h1 = if dmax <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dmax).powf(exponent)
    };
    Ok((100.0 * h0).min(h1).min(cap))
}
