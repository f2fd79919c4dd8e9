//! Crate-private numerics: spatial (6D) algebra and the dense kernels.
//! Nothing here knows about bodies or joints; the passes in
//! [`crate::algorithms`] and the constraint equations call it.
//!
//! One pivot rule per kind of kernel:
//!
//! - Cholesky (`M = Uᵀ U` column-major in [`cholesky`], fixed-size in
//!   [`cholesky_fixed`], tree-sparse `LᵀDL` in [`ltdl`], row-major
//!   `L Lᵀ` in [`dense`]): a pivot that is NaN or not above `rtol` times the
//!   diagonal entry it came from; [`PIVOT_RTOL`] for mass matrices.
//! - LU with partial pivoting ([`dense::lu_solve`]): a pivot not above
//!   `rtol` times the matrix's largest entry.
//!
//! (The articulated-body recursion's pivots, `D = Sᵀ I^A S`, follow the
//! Cholesky rule with the size of the terms that cancel in them as the
//! scale: `algorithms/aba.rs`.)

pub(crate) mod articulated_inertia;
pub(crate) mod cholesky;
pub(crate) mod cholesky_fixed;
pub(crate) mod dense;
pub(crate) mod inertia_rate;
pub(crate) mod ltdl;
pub(crate) mod spatial;
pub(crate) mod spd_inverse;
pub(crate) mod symmetric_product;
pub(crate) mod trig;

/// Relative pivot threshold of the Cholesky factorizations: below ~450 ulps
/// (1e-13) of the diagonal entry it came from, the pivot is round-off (the speed is
/// numerically dependent on earlier ones) and du/dt would be noise.
pub(crate) const PIVOT_RTOL: f64 = 1e-13;

/// A seeded linear congruential sequence for the unit tests of the dense
/// kernels: uniform in [0, 1), reproducible, no dependency.
#[cfg(test)]
pub(crate) fn test_sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut x = seed;
    move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A symmetric positive definite n x n matrix for the dense kernels' unit
/// tests: `Aᵀ A + n 1` with A from [`test_sequence`] in (−1, 1), then rows
/// and columns scaled by up to 10³ (a spread of scales).
#[cfg(test)]
pub(crate) fn test_spd(n: usize, seed: u64) -> nalgebra::DMatrix<f64> {
    use nalgebra::DMatrix;
    let mut unit = test_sequence(seed);
    let mut next = || unit() * 2.0 - 1.0;
    let a = DMatrix::from_fn(n, n, |_, _| next());
    let scale: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(3.0 * (i as f64 / n as f64)))
        .collect();
    let m = a.transpose() * &a + DMatrix::identity(n, n) * n as f64;
    DMatrix::from_fn(n, n, |i, j| m[(i, j)] * scale[i] * scale[j])
}
