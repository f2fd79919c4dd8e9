//! sin x and cos x of one argument together, inlined: the prescribed
//! motions and joint rotations of every evaluation need both, and a call
//! into the platform's `sincos` costs about as much as the arithmetic of a
//! small model's generated du/dt.
//!
//! The method is fdlibm's (Sun Microsystems, 1993; as in musl and FreeBSD),
//! restricted to the arguments an evaluation meets:
//!
//! - **Reduction** for |x| < 2²⁰·π/2: x = n·π/2 + r with n the nearest
//!   integer to x·2/π and r = y₀ + y₁ a double-double, by Cody and Waite's
//!   method with π/2 split in 33-bit pieces (each product n·p exact); a
//!   second and a third piece are taken only when x is close to a multiple
//!   of π/2 and the first subtraction cancels (|r| below 2⁻¹⁶ |x|, then
//!   2⁻⁴⁹ |x|).
//!   Above 2²⁰·π/2, and for NaN and ±∞, `f64::sin_cos` (the platform's
//!   full Payne–Hanek reduction).
//! - **Kernels** on |r| ≤ π/4: sin r ≈ r + r³ (S₁ + r² P(r²)) and cos r ≈
//!   1 − r²/2 + r⁴ Q(r²), fdlibm's minimax polynomials (approximation
//!   errors below 2⁻⁵⁸ on the interval, fdlibm's bounds), with the tail y₁
//!   carried to first order and 1 − r²/2 formed with its rounding error
//!   recovered.
//! - **Quadrant:** (sin, cos) of x from (sin r, cos r) by n mod 4.
//!
//! Each result is within 1 ulp of the exact value (fdlibm's bound), as the
//! platform's `sin` and `cos` are; `tests/trig.rs` checks this against
//! 60-digit references (worst 0.650 ulp for sin and 0.713 for cos there,
//! the platform's 0.561), the doubles nearest multiples of π/2 included. The two
//! are not always the same bits. The generic core's revolute rotations
//! (about coordinate and general axes), planar joints and
//! `Sinusoid`/`OneMinusCos` motions use these too, so generated and generic
//! code take the same sines.

/// 2/π to 53 bits. The constants below are fdlibm's, given by their bits.
pub(crate) const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2.
pub(crate) const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
/// π/2 minus [`PIO2_1`].
pub(crate) const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
/// The second 33 bits of π/2.
pub(crate) const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
/// π/2 minus the first two pieces.
pub(crate) const PIO2_2T: f64 = f64::from_bits(0x3ba3_198a_2e03_7073);
/// The third 33 bits of π/2.
pub(crate) const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000);
/// π/2 minus the first three pieces.
pub(crate) const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1);
/// 1.5·2⁵²: x + TO_INT − TO_INT rounds x to the nearest integer (ties to
/// even) for |x| < 2⁵¹, without a call on targets lacking `roundsd`.
pub(crate) const TO_INT: f64 = 1.5 / f64::EPSILON;
/// 2⁻¹⁶: a first reduction that leaves |r| below this times |x| has
/// cancelled so many bits that the second piece of π/2 is taken.
pub(crate) const CANCEL_16: f64 = 1.0 / 65_536.0;
/// 2⁻⁴⁹: the same test for the third piece, after the second reduction.
pub(crate) const CANCEL_49: f64 = 1.0 / 562_949_953_421_312.0;
/// 2⁻²⁷: below it sin r rounds to r (r³/6 < ulp(r)/2).
pub(crate) const TINY: f64 = 1.0 / 134_217_728.0;
/// Reduced here: |x| below this, just under 2²⁰·π/2 (n ≤ 2²⁰, so each
/// n·PIO2_k, a 33-bit piece times at most 21 bits, is exact).
pub(crate) const MEDIUM: f64 = 1_647_099.0;

/// fdlibm's sine coefficients: sin r ≈ r + S1 r³ + … + S6 r¹³ on |r| ≤ π/4.
pub(crate) const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
pub(crate) const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
pub(crate) const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
pub(crate) const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
pub(crate) const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
pub(crate) const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);
/// fdlibm's cosine coefficients: cos r ≈ 1 − r²/2 + C1 r⁴ + … + C6 r¹⁴.
pub(crate) const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
pub(crate) const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
pub(crate) const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
pub(crate) const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
pub(crate) const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
pub(crate) const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

/// sin r for |r| ≤ π/4.
#[inline(always)]
fn kernel_sin0(r0: f64) -> f64 {
    if r0.abs() < TINY {
        // sin r = r to the last bit, and −0 stays −0.
        return r0;
    }
    let z = r0 * r0;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    r0 + z * r0 * (S1 + z * r)
}

/// sin(y0 + y1) for |y0 + y1| ≤ π/4, |y1| ≤ ulp(y0)/2.
#[inline(always)]
fn kernel_sin(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * y0;
    // sin(y0 + y1) ≈ sin y0 + y1 cos y0, cos y0 ≈ 1 − z/2.
    y0 - ((z * (0.5 * y1 - v * r) - y1) - v * S1)
}

/// cos(y0 + y1) for |y0 + y1| ≤ π/4, |y1| ≤ ulp(y0)/2.
#[inline(always)]
fn kernel_cos(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    // (1 − one_minus_hz) − hz is the rounding error of 1 − hz (exact: the
    // subtraction 1 − one_minus_hz is, by Sterbenz's lemma); −y0·y1 is
    // the tail's first-order term, −sin y0 · y1.
    one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * r - y0 * y1))
}

/// n and the double-double r = y0 + y1 with x = n·π/2 + r, |r| ≲ π/4, for
/// |x| < [`MEDIUM`].
#[inline(always)]
fn reduce(x: f64) -> (i64, f64, f64) {
    let f = x * INV_PIO2 + TO_INT - TO_INT;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    // fdlibm compares binades (more than 16, then 49, lost); these
    // comparisons hold whenever those do (and the C printer can repeat
    // them with `math.h` alone).
    let ax = x.abs();
    if y0.abs() < ax * CANCEL_16 {
        // x is near a multiple of π/2: the next 33 bits of π/2.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if y0.abs() < ax * CANCEL_49 {
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    (f as i64, y0, (r - y0) - w)
}

/// (sin x, cos x), each within 1 ulp of the exact values (fdlibm's method:
/// Cody–Waite reduction by 33-bit pieces of π/2 below 2²⁰·π/2, the
/// platform's functions above; minimax kernels on |r| ≤ π/4); NaN for NaN
/// and ±∞. The same bits as [`sin`] and [`cos`].
///
/// ```
/// use kane::codegen::{cos, sin, sin_cos};
/// let (s, c) = sin_cos(2.5);
/// assert_eq!((s, c), (sin(2.5), cos(2.5)));
/// // Within 1 ulp of the platform's (itself within 1 ulp of the exact).
/// assert!((s - 2.5f64.sin()).abs() <= 2.0 * f64::EPSILON * s.abs());
/// assert!((c - 2.5f64.cos()).abs() <= 2.0 * f64::EPSILON * c.abs());
/// assert!(sin_cos(f64::NAN).0.is_nan());
/// ```
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= core::f64::consts::FRAC_PI_4 {
        return (kernel_sin0(x), kernel_cos(x, 0.0));
    }
    if ax >= MEDIUM || ax.is_nan() {
        return (x.sin(), x.cos());
    }
    let (n, y0, y1) = reduce(x);
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x within 1 ulp (module docs): `sin_cos(x).0`.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    let ax = x.abs();
    if ax <= core::f64::consts::FRAC_PI_4 {
        return kernel_sin0(x);
    }
    if ax >= MEDIUM || ax.is_nan() {
        return x.sin();
    }
    let (n, y0, y1) = reduce(x);
    match n & 3 {
        0 => kernel_sin(y0, y1),
        1 => kernel_cos(y0, y1),
        2 => -kernel_sin(y0, y1),
        _ => -kernel_cos(y0, y1),
    }
}

/// cos x within 1 ulp (module docs): `sin_cos(x).1`.
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    let ax = x.abs();
    if ax <= core::f64::consts::FRAC_PI_4 {
        return kernel_cos(x, 0.0);
    }
    if ax >= MEDIUM || ax.is_nan() {
        return x.cos();
    }
    let (n, y0, y1) = reduce(x);
    match n & 3 {
        0 => kernel_cos(y0, y1),
        1 => -kernel_sin(y0, y1),
        2 => -kernel_cos(y0, y1),
        _ => kernel_sin(y0, y1),
    }
}
