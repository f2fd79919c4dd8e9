//! `kane::codegen::{sin, cos, sin_cos}` (src/math/trig.rs, the sines and
//! cosines of generated code) against 60-digit references from mpmath
//! (tests/data/trig_reference.json, written by scripts/trig_reference.py):
//! every result within 1 ulp of the exact value, as the platform's `sin`
//! and `cos` are, over small, medium and huge arguments and the doubles
//! nearest multiples of π/2, where the reduction cancels (down to 1.4e-22
//! |x|, where it needs its third piece of π/2).

use kane::codegen::{cos, sin, sin_cos};

fn rows() -> Vec<[f64; 5]> {
    let v: serde_json::Value =
        serde_json::from_str(include_str!("data/trig_reference.json")).unwrap();
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| std::array::from_fn(|k| r[k].as_f64().unwrap()))
        .collect()
}

/// The error of `y` in ulps of the exact value `rn + lo` (`rn` its nearest
/// double): `y − rn` is exact for `y` within a few ulps of `rn`.
fn ulps(y: f64, rn: f64, lo: f64) -> f64 {
    let ulp = if rn == 0.0 {
        f64::from_bits(1)
    } else {
        let e = rn.abs().log2().floor();
        2f64.powf(e - 52.0).max(f64::from_bits(1))
    };
    ((y - rn) - lo).abs() / ulp
}

#[test]
fn within_one_ulp_of_the_exact_values() {
    let rows = rows();
    assert!(rows.len() > 5000, "{} rows", rows.len());
    let (mut worst_sin, mut worst_cos, mut worst_std) = (0.0f64, 0.0f64, 0.0f64);
    let mut failures = Vec::new();
    for &[x, s_rn, s_lo, c_rn, c_lo] in &rows {
        let (s, c) = sin_cos(x);
        assert_eq!(s.to_bits(), sin(x).to_bits(), "sin_cos({x:e}).0 is not sin");
        assert_eq!(c.to_bits(), cos(x).to_bits(), "sin_cos({x:e}).1 is not cos");
        let (es, ec) = (ulps(s, s_rn, s_lo), ulps(c, c_rn, c_lo));
        worst_sin = worst_sin.max(es);
        worst_cos = worst_cos.max(ec);
        worst_std = worst_std
            .max(ulps(x.sin(), s_rn, s_lo))
            .max(ulps(x.cos(), c_rn, c_lo));
        if !(es < 1.0 && ec < 1.0) {
            failures.push(format!("x = {x:e}: sin {es:.3} ulp, cos {ec:.3} ulp"));
        }
    }
    eprintln!(
        "{} arguments: worst sin {worst_sin:.3} ulp, worst cos {worst_cos:.3} ulp \
         (the platform's: {worst_std:.3} ulp)",
        rows.len()
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn exact_where_the_values_are_exact_and_nan_where_undefined() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let (s, c) = sin_cos(-0.0);
    assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    let tiny = f64::from_bits(1);
    assert_eq!(sin_cos(tiny), (tiny, 1.0));
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
        assert!(sin(x).is_nan() && cos(x).is_nan());
    }
}

#[test]
fn odd_and_even_and_periodic_to_round_off() {
    // sin(−x) = −sin x and cos(−x) = cos x hold bit for bit (the reduction
    // and kernels are odd in x); a shift by 2π moves the result by no
    // more than the rounding of x + 2π, ≤ |x| ε.
    let mut x = 0.123_456_789_f64;
    for _ in 0..20_000 {
        x = (x * 1.618_033_988_75 + 0.577).rem_euclid(2000.0) - 1000.0;
        let (s, c) = sin_cos(x);
        let (sm, cm) = sin_cos(-x);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            ((-sm).to_bits(), cm.to_bits()),
            "x = {x}"
        );
        let y = x + 2.0 * std::f64::consts::PI;
        let (sy, cy) = sin_cos(y);
        let shift =
            (y - x - 2.0 * std::f64::consts::PI).abs() + 4.0 * f64::EPSILON * (1.0 + y.abs());
        assert!(
            (sy - s).abs() <= shift && (cy - c).abs() <= shift,
            "x = {x}"
        );
        assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON, "x = {x}");
    }
}

/// |x| below which `kane` reduces the argument itself (src/math/trig.rs's
/// `MEDIUM`, just under 2²⁰·π/2); above it the platform's reduction.
const REDUCED_BELOW: f64 = 1_647_099.0;

#[test]
fn the_data_reaches_each_round_of_the_reduction() {
    // For x = nπ/2 + r, |r| ≤ π/4, the smaller of |sin x| and |cos x| is
    // |sin r|, within [0.9 |r|, |r|]: the references give |r| without the
    // code under test. The reduction takes a second piece of π/2 when |r| <
    // 2⁻¹⁶ |x| and a third when |r| < 2⁻⁴⁹ |x|. A cargo-mutants run passed
    // with the third round deleted (and with a sign flipped in the second or
    // third) while the data had no argument within 2⁻⁶⁶ |x| of a multiple of
    // π/2 and 10 taking the second round alone: keep both kinds.
    let rows = rows();
    let reduced = || {
        rows.iter()
            .filter(|r| r[0].abs() > std::f64::consts::FRAC_PI_4 && r[0].abs() < REDUCED_BELOW)
            .map(|r| r[1].abs().min(r[3].abs()) / r[0].abs())
    };
    let third = reduced().filter(|&m| m < 2f64.powi(-66)).count();
    let second_only = reduced()
        .filter(|&m| m > 2f64.powi(-48) && m < 2f64.powi(-17))
        .count();
    assert!(
        third >= 50,
        "{third} arguments within 2^-66 |x| of a multiple of π/2"
    );
    assert!(
        second_only >= 1000,
        "{second_only} arguments taking the second round alone"
    );
}
