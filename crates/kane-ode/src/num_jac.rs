//! The finite-difference Jacobian a system without its own gets: forward
//! differences with per-column increments adapted from call to call
//! (Salane's method, as SciPy's `num_jac` and MATLAB's `numjac`).
//!
//! Facts used: D. E. Salane, *Adaptive routines for forming Jacobians
//! numerically*, Sandia report SAND86-1319 (1986); L. F. Shampine and
//! M. W. Reichelt, *The MATLAB ODE Suite*, SIAM J. Sci. Comput. 18 (1997)
//! 1–22, §4 (its use in `ode15s`); the constants and the order of the tests
//! as in SciPy's `num_jac` (`scipy/integrate/_ivp/common.py`, dense case).

use crate::buffer::check_len;
use crate::{OdeError, OdeSystem};

const EPS: f64 = f64::EPSILON;
/// A difference below eps^(7/8) of the scale is mostly round-off: retried.
const DIFF_REJECT: f64 = 2.0097183471152322e-14; // EPS.powf(0.875)
/// Below eps^(3/4) of the scale: the next increment is ten times larger.
const DIFF_SMALL: f64 = 1.8189894035458565e-12; // EPS.powf(0.75)
/// Above eps^(1/4) of the scale: the next increment is ten times smaller.
const DIFF_BIG: f64 = 1.220703125e-4; // EPS.powf(0.25)
/// The smallest factor, 10³ eps (SciPy's).
const MIN_FACTOR: f64 = 1e3 * EPS;
/// The largest factor, 0.1 (MATLAB's `numjac`, `facmax`; SciPy has none):
/// a column on which f does not depend has a zero difference at every call,
/// and its factor would otherwise grow tenfold per call until the increment
/// overflows.
const MAX_FACTOR: f64 = 0.1;
/// The first factor of every column, √eps.
const INITIAL_FACTOR: f64 = 1.4901161193847656e-8; // EPS.sqrt()
/// A column's scale when both its threshold and |y_j| are zero (Hairer's
/// floor of the old rule; a stepper's thresholds are its atol, never 0).
const FALLBACK_SCALE: f64 = 1e-5;

/// Length of the `work` buffer of [`finite_difference_jacobian`] for `n`
/// state components (5n), `None` if it overflows.
pub fn finite_difference_work_len(n: usize) -> Option<usize> {
    n.checked_mul(5)
}

/// Prepares the `work` buffer of [`finite_difference_jacobian`] (5n values,
/// n = `threshold.len()`) for a new integration: every column's increment
/// factor is set to √eps and its threshold to `threshold` (a stepper passes
/// its absolute tolerances).
///
/// # Errors
/// [`OdeError::StateLength`] if `work` is not 5n values long.
pub fn init_finite_difference_work(work: &mut [f64], threshold: &[f64]) -> Result<(), OdeError> {
    let n = threshold.len();
    check_len(
        "jacobian work",
        finite_difference_work_len(n).unwrap_or(usize::MAX),
        work.len(),
    )?;
    let (factor, rest) = work.split_at_mut(n);
    factor.fill(INITIAL_FACTOR);
    rest[..n].copy_from_slice(threshold);
    rest[n..].fill(0.0);
    Ok(())
}

/// The finite-difference Jacobian of [`OdeSystem::jacobian`]'s default
/// (same arguments), callable from an override that wants it for some
/// states only.
///
/// Column j is the forward difference
/// J_{·j} = (f(t, y + h_j e_j) − f(t, y)) / h_j with the increment
///
/// h_j = (y_j + σ_j r_j · max(θ_j, |y_j|)) − y_j,  σ_j = sign f_j (+1 at 0),
///
/// (the increment as represented in floating point) where θ_j is the
/// column's threshold (the stepper's atol_j: a component that decays to far
/// below atol is perturbed on the scale of atol, not of its own value) and
/// r_j a factor kept from call to call in `work` (√eps at first). Let
/// Δ = max_i |f_i(y + h_j e_j) − f_i(y)|, at the row k, and
/// s = max(|f_k(y)|, |f_k(y + h_j e_j)|) the scale of f there. Then
///
/// - if Δ < eps^(7/8) s, the difference is mostly round-off: column j is
///   evaluated again with 10 r_j, and that quotient (and 10 r_j) is kept if
///   its Δ'/s' is larger (one more evaluation);
/// - afterwards r_j grows tenfold if Δ < eps^(3/4) s, shrinks tenfold if
///   Δ > eps^(1/4) s, and is kept within [10³ eps, 0.1] (the upper bound is
///   MATLAB's; without it the factor of a column on which f does not
///   depend grows tenfold per call until the increment overflows).
///
/// This is Salane's adaptive rule (1986) in the form of SciPy's `num_jac`
/// (its constants; the bound 0.1 from MATLAB's)
/// and of `numjac` in the MATLAB ODE Suite (Shampine & Reichelt 1997),
/// where `ode15s` uses it. It costs n evaluations of f, plus one per
/// refined column.
///
/// `work` holds 5n values: the factors r, the thresholds θ, and scratch
/// for the perturbed state and two derivatives. Its first 2n persist from
/// call to call: prepare it once with [`init_finite_difference_work`]. A
/// factor that is not positive and finite is taken as √eps; a column whose
/// max(θ_j, |y_j|) is zero or not finite is scaled by 10⁻⁵ instead. Nothing
/// is allocated.
///
/// # Errors
/// [`OdeError::StateLength`] if `jac` is not n², or `work` not 5n, values
/// long (n = `y.len()`, which `f` must match), and whatever `rhs` returns.
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(
    sys: &mut S,
    t: f64,
    y: &[f64],
    f: &[f64],
    jac: &mut [f64],
    work: &mut [f64],
) -> Result<(), OdeError> {
    let n = y.len();
    check_len("f", n, f.len())?;
    check_len("jacobian", n.saturating_mul(n), jac.len())?;
    check_len(
        "jacobian work",
        finite_difference_work_len(n).unwrap_or(usize::MAX),
        work.len(),
    )?;
    let (factor, rest) = work.split_at_mut(n);
    let (threshold, rest) = rest.split_at_mut(n);
    let (yp, rest) = rest.split_at_mut(n);
    let (fp, fp2) = rest.split_at_mut(n);
    yp.copy_from_slice(y);
    for j in 0..n {
        if !(factor[j].is_finite() && factor[j] > 0.0) {
            factor[j] = INITIAL_FACTOR;
        }
        factor[j] = factor[j].min(MAX_FACTOR);
        let mut y_scale = threshold[j].max(y[j].abs());
        if !(y_scale.is_finite() && y_scale > 0.0) {
            y_scale = FALLBACK_SCALE;
        }
        // Towards where the solution goes (SciPy: "as ODE dominates").
        if f[j] < 0.0 {
            y_scale = -y_scale;
        }
        let increment = |r: f64| (y[j] + r * y_scale) - y[j];
        let mut h = increment(factor[j]);
        // An increment lost to round-off: y_scale ≥ |y_j| makes r = 0.1
        // always representable; the bound ends the loop for a non-finite
        // y_j too.
        while h == 0.0 && factor[j] < MAX_FACTOR {
            factor[j] = (10.0 * factor[j]).min(MAX_FACTOR);
            h = increment(factor[j]);
        }
        yp[j] = y[j] + h;
        sys.rhs(t, yp, fp)?;
        let (mut diff, mut scale) = max_difference(fp, f);
        if diff < DIFF_REJECT * scale {
            // Mostly round-off: try a ten times larger increment.
            let r_new = (10.0 * factor[j]).min(MAX_FACTOR);
            let h_new = increment(r_new);
            yp[j] = y[j] + h_new;
            sys.rhs(t, yp, fp2)?;
            let (diff_new, scale_new) = max_difference(fp2, f);
            if diff * scale_new < diff_new * scale {
                factor[j] = r_new;
                h = h_new;
                fp.copy_from_slice(fp2);
                (diff, scale) = (diff_new, scale_new);
            }
        }
        for ((d, fp), f) in jac[j * n..(j + 1) * n].iter_mut().zip(fp.iter()).zip(f) {
            *d = (fp - f) / h;
        }
        yp[j] = y[j];
        if diff < DIFF_SMALL * scale {
            factor[j] *= 10.0;
        }
        if diff > DIFF_BIG * scale {
            factor[j] *= 0.1;
        }
        factor[j] = factor[j].clamp(MIN_FACTOR, MAX_FACTOR);
    }
    Ok(())
}

/// Δ = max_i |f_p,i − f_i| and the scale max(|f_k|, |f_p,k|) at the first
/// row k where it is reached (a NaN difference counts as the largest, so
/// that it is not hidden).
fn max_difference(fp: &[f64], f: &[f64]) -> (f64, f64) {
    let mut k = 0;
    let mut diff = 0.0f64;
    for (i, (a, b)) in fp.iter().zip(f).enumerate() {
        let d = (a - b).abs();
        if d.is_nan() {
            return (d, f64::NAN);
        }
        if d > diff {
            (k, diff) = (i, d);
        }
    }
    match (fp.get(k), f.get(k)) {
        (Some(a), Some(b)) => (diff, a.abs().max(b.abs())),
        _ => (0.0, 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;

    #[test]
    fn constants_are_the_powers_of_eps() {
        assert_eq!(DIFF_REJECT, EPS.powf(0.875));
        assert_eq!(DIFF_SMALL, EPS.powf(0.75));
        assert_eq!(DIFF_BIG, EPS.powf(0.25));
        assert_eq!(INITIAL_FACTOR, EPS.sqrt());
    }

    fn run(
        sys: &mut FnSystem<impl FnMut(f64, &[f64], &mut [f64])>,
        y: &[f64],
        work: &mut [f64],
    ) -> (Vec<f64>, usize) {
        let n = y.len();
        let mut f = vec![0.0; n];
        sys.rhs(0.0, y, &mut f).unwrap();
        let mut jac = vec![0.0; n * n];
        finite_difference_jacobian(sys, 0.0, y, &f, &mut jac, work).unwrap();
        (jac, n)
    }

    #[test]
    fn a_round_off_column_is_refined() {
        // f = 1 + 5e-7 y at y = 1: column 0's difference 5e-7·√eps ≈ 7e-15
        // is below eps^(7/8) ≈ 2.0e-14 of |f_0| ≈ 1 (about 30 ulps: a
        // quotient good to a few percent), so it is retried with 10 √eps
        // and that one is kept (a larger relative difference); the factor
        // then grows tenfold once more (the difference is still below
        // eps^(3/4) of the scale).
        let evals = std::cell::Cell::new(0);
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| {
            evals.set(evals.get() + 1);
            d[0] = 1.0 + 5e-7 * y[0];
        });
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        let (jac, _) = run(&mut sys, &[1.0], &mut work);
        // One evaluation for f, one per column, one for the refinement.
        assert_eq!(evals.get(), 3);
        assert_eq!(work[0], 100.0 * EPS.sqrt());
        // The refined quotient: h = 10√eps, and the round-off of f_0
        // (eps/2) is a relative error of eps/(2 · 5e-7 · h) ≈ 1.5e-3.
        assert!((jac[0] - 5e-7).abs() < 2e-3 * 5e-7, "{}", jac[0]);
    }

    #[test]
    fn a_clean_column_is_not_refined_and_the_factor_shrinks_when_large() {
        // f = 1e3 y: Δ/s = h·1e3 / (1e3 (1 + h)) ≈ h, above eps^(1/4)
        // only with a large factor.
        let evals = std::cell::Cell::new(0);
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| {
            evals.set(evals.get() + 1);
            d[0] = 1e3 * y[0];
        });
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        let (jac, _) = run(&mut sys, &[1.0], &mut work);
        assert_eq!(evals.get(), 2);
        assert!((jac[0] - 1e3).abs() < 1e-4, "{}", jac[0]);
        assert_eq!(work[0], EPS.sqrt(), "Δ/s ≈ √eps: unchanged");
        work[0] = 1e-3;
        let _ = run(&mut sys, &[1.0], &mut work);
        assert!((work[0] - 1e-4).abs() < 1e-18, "{}", work[0]);
    }

    #[test]
    fn the_increment_follows_atol_for_a_tiny_component() {
        // y_1 = 1e-13 with atol 1e-10: h = √eps · 1e-10 signed as f_1 < 0,
        // and the quotient of f_1 = −3e7 y_1² is −6e7 y_1 to first order.
        let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = -y[0];
            d[1] = -3e7 * y[1] * y[1];
        });
        let y = [1.0, 1e-13];
        let mut work = vec![0.0; 10];
        init_finite_difference_work(&mut work, &[1e-10, 1e-10]).unwrap();
        let (jac, n) = run(&mut sys, &y, &mut work);
        let h = -EPS.sqrt() * 1e-10;
        let expected = -3e7 * (2.0 * y[1] + h);
        assert!((jac[1 + n] - expected).abs() < 1e-6 * expected.abs());
        assert_eq!(jac[n], 0.0);
    }

    #[test]
    fn the_factor_of_a_column_f_ignores_stops_at_0_1() {
        // f_0 does not depend on y_1: Δ = 0 at every call, so the factor
        // grows (and the refinement is tried) every time, but not past 0.1
        // (400 calls would overflow a tenfold growth).
        let mut sys = FnSystem::new(2, |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = -y[0];
            d[1] = -y[0];
        });
        let mut work = vec![0.0; 10];
        init_finite_difference_work(&mut work, &[1e-6, 1e-6]).unwrap();
        for _ in 0..400 {
            let (jac, n) = run(&mut sys, &[1.0, 1e300], &mut work);
            assert_eq!(jac[n], 0.0);
            assert_eq!(jac[n + 1], 0.0);
            assert!((jac[0] + 1.0).abs() < 1e-6 && (jac[1] + 1.0).abs() < 1e-6);
        }
        // The literal, not the constant: a changed bound must fail here.
        assert_eq!(work[1], 0.1);
    }

    #[test]
    fn the_factor_of_a_column_at_a_zero_of_f_stops_at_1e3_eps() {
        // f = y − 1 at y = 1: f(y) = 0, so Δ/s = 1 > eps^(1/4) at every
        // call and the factor shrinks tenfold per call, down to 10³ eps
        // (25 calls from √eps would reach 1e-33 without the bound); the
        // quotient of a linear f stays exact.
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = y[0] - 1.0);
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        for _ in 0..25 {
            let (jac, _) = run(&mut sys, &[1.0], &mut work);
            assert!((jac[0] - 1.0).abs() < 1e-3, "{}", jac[0]);
        }
        assert_eq!(work[0], 1e3 * f64::EPSILON);
    }

    #[test]
    fn an_increment_lost_to_round_off_is_enlarged_until_it_is_not() {
        // A kept factor of 1e-300 gives (y + 1e-300 y) − y = 0: the factor
        // grows tenfold until the increment is representable, so the
        // quotient is finite (about 1e3 to a few per cent: h is a few ulps
        // of y, refined once tenfold) instead of 0/0.
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = 1e3 * y[0]);
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        work[0] = 1e-300;
        let (jac, _) = run(&mut sys, &[1.0], &mut work);
        assert!((jac[0] - 1e3).abs() < 0.1 * 1e3, "{}", jac[0]);
        assert!(work[0] >= 1e3 * f64::EPSILON, "{}", work[0]);
        // Tenfold at a time: it stops at the first factor that moves y
        // (about 1e-15) and ends near the round-off floor, not at the
        // largest factor.
        assert!(work[0] < 1e-11, "{}", work[0]);
    }

    #[test]
    fn a_refined_difference_is_kept_only_if_relatively_larger() {
        // f = 1e3 + 1e-4 g(y − 1), g(x) = x up to 2H (H = √eps, the first
        // increment) and falling beyond, to H/2 at 10H: the first
        // difference, 1.5e-12, is round-off for |f| = 1e3 (below
        // eps^(7/8) · 1e3 = 2e-11), the tenfold one is half of it, so the
        // first quotient, 1e-4, is kept (to the ulps of 1e3 it resolves).
        let h = INITIAL_FACTOR;
        let g = move |x: f64| {
            if x <= 2.0 * h {
                x
            } else {
                2.0 * h - (x - 2.0 * h) * 0.1875
            }
        };
        let mut sys = FnSystem::new(1, move |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = 1e3 + 1e-4 * g(y[0] - 1.0)
        });
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        let (jac, _) = run(&mut sys, &[1.0], &mut work);
        assert!((jac[0] - 1e-4).abs() < 2e-5, "{}", jac[0]);
    }

    #[test]
    fn the_scale_is_that_of_the_first_row_reaching_the_largest_difference() {
        // Column 0 moves f_0 = 1 + a y_0 and f_1 = 2^20 + a y_0 by exactly
        // 2^-10 each (h = 2^-26, a = 2^16): measured against |f_0| ≈ 1 the
        // difference is above eps^(1/4), so the factor shrinks tenfold;
        // against |f_1| it would not be.
        let a = 65536.0;
        let mut sys = FnSystem::new(2, move |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = 1.0 + a * y[0];
            d[1] = 1048576.0 + a * y[0];
        });
        let mut work = vec![0.0; finite_difference_work_len(2).unwrap()];
        init_finite_difference_work(&mut work, &[1.0, 1.0]).unwrap();
        work[0] = 2f64.powi(-26);
        let (jac, _) = run(&mut sys, &[0.0, 0.0], &mut work);
        assert_eq!(jac[0], a);
        assert_eq!(jac[1], a);
        assert_eq!(work[0], 2f64.powi(-26) * 0.1);
    }

    #[test]
    fn lengths_are_checked_and_a_zero_work_buffer_is_usable() {
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| d[0] = -y[0]);
        let mut jac = [0.0];
        let err =
            finite_difference_jacobian(&mut sys, 0.0, &[1.0], &[-1.0], &mut jac, &mut [0.0; 2]);
        assert!(matches!(err, Err(OdeError::StateLength { .. })), "{err:?}");
        // Zero factors and thresholds: √eps and the 1e-5 floor (y = 0).
        let mut work = [0.0; 5];
        finite_difference_jacobian(&mut sys, 0.0, &[0.0], &[0.0], &mut jac, &mut work).unwrap();
        assert!((jac[0] + 1.0).abs() < 1e-7, "{}", jac[0]);
        assert!(init_finite_difference_work(&mut [0.0; 4], &[1.0]).is_err());
    }

    #[test]
    fn the_increment_goes_where_f_points_and_forwards_where_f_vanishes() {
        // f = y² − 1 at y = 1 has f = 0: SciPy's sign rule (f ≥ 0: +1)
        // takes a forward difference, (f(1 + h) − f(1)) / h = 2 + h above
        // the derivative 2; at y = −1 + 1e-3 (f < 0, J = −2 + 2e-3) the
        // increment goes towards −∞: a backward difference, 2y − h below J.
        let mut sys = FnSystem::new(1, |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[0] * y[0] - 1.0
        });
        let mut work = vec![0.0; 5];
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        let (jac, _) = run(&mut sys, &[1.0], &mut work);
        assert!(jac[0] > 2.0 && jac[0] - 2.0 < 1e-6, "{}", jac[0]);
        let y = -1.0 + 1e-3;
        init_finite_difference_work(&mut work, &[1e-6]).unwrap();
        let (jac, _) = run(&mut sys, &[y], &mut work);
        assert!(jac[0] < 2.0 * y && 2.0 * y - jac[0] < 1e-6, "{}", jac[0]);
    }
}
