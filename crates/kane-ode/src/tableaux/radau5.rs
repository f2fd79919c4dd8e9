//! The Radau IIA method of order 5 (three stages), the coefficients of
//! [`Radau5`](crate::Radau5): nodes, error weights, and the transformation
//! A⁻¹ = T Λ T⁻¹ that splits the Newton iteration into one real and one
//! complex system (Hairer & Wanner, *Solving ODEs II*, §IV.8; the constants
//! as in SciPy's `scipy/integrate/_ivp/radau.py`).

// The transformation constants are quoted with all their published digits.
#![allow(clippy::excessive_precision)]

use nalgebra::Complex;

pub(crate) const SQRT6: f64 = 2.449_489_742_783_178;

/// Nodes c_i of the three stages: (4 ∓ √6)/10 and 1.
pub const C: [f64; 3] = [(4.0 - SQRT6) / 10.0, (4.0 + SQRT6) / 10.0, 1.0];

/// Error-estimate weights e (applied to Z, divided by h):
/// (−13 − 7√6, −13 + 7√6, −1)/3.
pub const E: [f64; 3] = [
    (-13.0 - 7.0 * SQRT6) / 3.0,
    (-13.0 + 7.0 * SQRT6) / 3.0,
    -1.0 / 3.0,
];

/// The real eigenvalue of A⁻¹: 3 + 3^{2/3} − 3^{1/3}.
pub(crate) const MU_REAL: f64 = 3.637_834_252_744_496;

/// The complex eigenvalue of A⁻¹ with negative imaginary part:
/// 3 + (3^{1/3} − 3^{2/3})/2 − i (3^{5/6} + 3^{7/6})/2.
pub(crate) const MU_COMPLEX: Complex<f64> = Complex {
    re: 2.681_082_873_627_752,
    im: -3.050_430_199_247_411,
};

/// T of A⁻¹ = T Λ T⁻¹ (columns: the real eigenvector, then the real and
/// imaginary parts of the complex one).
pub(crate) const T: [[f64; 3]; 3] = [
    [
        0.094_438_762_488_975_24,
        -0.141_255_295_020_954_21,
        0.030_029_194_105_147_42,
    ],
    [
        0.250_213_122_965_333_32,
        0.204_129_352_293_799_94,
        -0.382_942_112_757_261_92,
    ],
    [1.0, 1.0, 0.0],
];

/// T⁻¹.
pub(crate) const TI: [[f64; 3]; 3] = [
    [
        4.178_718_591_551_904_28,
        0.327_682_820_761_062_37,
        0.523_376_445_499_449_51,
    ],
    [
        -4.178_718_591_551_904_28,
        -0.327_682_820_761_062_37,
        0.476_623_554_500_550_44,
    ],
    [
        0.502_872_634_945_786_82,
        -2.571_926_949_855_605_22,
        0.596_039_204_828_224_92,
    ],
];

/// The collocation polynomial's coefficients from Z: y(t_n + θh) = y_n +
/// Σ_k θ^{k+1} Σ_i Z_i P[i][k].
pub(crate) const P: [[f64; 3]; 3] = [
    [
        13.0 / 3.0 + 7.0 * SQRT6 / 3.0,
        -23.0 / 3.0 - 22.0 * SQRT6 / 3.0,
        10.0 / 3.0 + 5.0 * SQRT6,
    ],
    [
        13.0 / 3.0 - 7.0 * SQRT6 / 3.0,
        -23.0 / 3.0 + 22.0 * SQRT6 / 3.0,
        10.0 / 3.0 - 5.0 * SQRT6,
    ],
    [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0],
];

#[cfg(test)]
// The check indexes two matrices with one index pair.
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn constants_match_their_closed_forms() {
        assert!((SQRT6 - 6f64.sqrt()).abs() < 1e-15);
        let c3 = 3f64.cbrt();
        assert!((MU_REAL - (3.0 + c3 * c3 - c3)).abs() < 1e-14);
        assert!((MU_COMPLEX.re - (3.0 + 0.5 * (c3 - c3 * c3))).abs() < 1e-14);
        let im = -0.5 * (3f64.powf(5.0 / 6.0) + 3f64.powf(7.0 / 6.0));
        assert!((MU_COMPLEX.im - im).abs() < 1e-14);
        // T T⁻¹ = I.
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| T[i][k] * TI[k][j]).sum();
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-14, "({i},{j}): {s}");
            }
        }
    }
}
