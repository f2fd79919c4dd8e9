//! `out = −A B` for column-major n x n matrices with `A` symmetric: the
//! products `−M⁻¹ ∂τ/∂x` of the derivatives of du/dt. No allocation (the
//! matrix-multiply crates behind `DMatrix::gemm` allocate packing buffers).
//!
//! Every entry is `out_ic = −Σ_k a_ki b_kc`, summed in the order of k with
//! one rounded product and one rounded sum per step (no fused
//! multiply-add). The blocking only decides which entries share registers:
//! blocks of up to 4 columns of `out` times 4 rows (8 rows in AVX2
//! registers, where the CPU has them, detected at run time), each step
//! loading 4 or 8 contiguous entries of a column of `A` (its row, by
//! symmetry) that serve every column of the block. So the value of an entry
//! never depends on the block it fell in, nor on the CPU: the AVX2 path and
//! the portable one give the same bits (up to the payload of a NaN, which
//! Rust leaves unspecified; tested below).

use nalgebra::DMatrix;

/// `out = −A B` (see the module docs).
pub(crate) fn neg_mul_symmetric(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx2")
    {
        // SAFETY: the CPU has AVX-512F and AVX2 (detected just above), the
        // requirements of calling this `target_feature` function.
        unsafe { neg_mul_avx512(a, b, out) };
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (detected just above), the one
        // requirement of calling a `target_feature(enable = "avx2")` function.
        unsafe { neg_mul_avx2(a, b, out) };
        return;
    }
    neg_mul_portable(a, b, out);
}

/// The block of `out` with rows `i..i + R` and columns `j..j + C`.
#[inline(always)]
fn block<const R: usize, const C: usize>(
    a: &[f64],
    b: &[f64],
    n: usize,
    i: usize,
    j: usize,
    out: &mut [f64],
) {
    let mut acc = [[0.0f64; R]; C];
    let cols: [&[f64]; C] = std::array::from_fn(|c| &b[(j + c) * n..(j + c + 1) * n]);
    for (k, a_col) in a.chunks_exact(n).enumerate() {
        let ak = &a_col[i..i + R];
        for (acc_c, col) in acc.iter_mut().zip(&cols) {
            let bk = col[k];
            for (x, a_rk) in acc_c.iter_mut().zip(ak) {
                *x += a_rk * bk;
            }
        }
    }
    for (c, acc_c) in acc.iter().enumerate() {
        let at = (j + c) * n + i;
        for (o, x) in out[at..at + R].iter_mut().zip(acc_c) {
            *o = -x;
        }
    }
}

/// [`block`] for the `rows` (1 to 4) left at `i` and `C` columns.
#[inline(always)]
fn rows<const C: usize>(a: &[f64], b: &[f64], n: usize, i: usize, j: usize, out: &mut [f64]) {
    match n - i {
        1 => block::<1, C>(a, b, n, i, j, out),
        2 => block::<2, C>(a, b, n, i, j, out),
        3 => block::<3, C>(a, b, n, i, j, out),
        _ => block::<4, C>(a, b, n, i, j, out),
    }
}

/// Runs `$body` for each block of up to 4 columns starting at column `$j`,
/// with its width `$cols` a constant (so the blocks are monomorphized).
macro_rules! by_columns {
    ($n:expr, |$j:ident, $cols:ident| $body:expr) => {
        let n = $n;
        let mut $j = 0;
        while $j < n {
            match n - $j {
                1 => {
                    const $cols: usize = 1;
                    $body
                }
                2 => {
                    const $cols: usize = 2;
                    $body
                }
                3 => {
                    const $cols: usize = 3;
                    $body
                }
                _ => {
                    const $cols: usize = 4;
                    $body
                }
            }
            $j += 4;
        }
    };
}

#[inline(always)]
fn neg_mul_portable(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b, out) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    by_columns!(n, |j, C| {
        for i in (0..n).step_by(4) {
            rows::<C>(a, b, n, i, j, out);
        }
    });
}

/// The same entries as [`neg_mul_portable`], 8 or 4 rows to a block in
/// 256-bit registers (the rows left over by the portable blocks).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn neg_mul_avx2(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b, out) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    by_columns!(n, |j, C| {
        let mut i = 0;
        while i + 8 <= n {
            block_avx2::<C, 2>(a, b, n, i, j, out);
            i += 8;
        }
        if i + 4 <= n {
            block_avx2::<C, 1>(a, b, n, i, j, out);
            i += 4;
        }
        if i < n {
            rows::<C>(a, b, n, i, j, out);
        }
    });
}

/// [`block`] with `R = 4 W` rows held in `W` registers per column.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn block_avx2<const C: usize, const W: usize>(
    a: &[f64],
    b: &[f64],
    n: usize,
    i: usize,
    j: usize,
    out: &mut [f64],
) {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd, _mm256_xor_pd,
    };
    let mut acc: [[__m256d; W]; C] = [[_mm256_setzero_pd(); W]; C];
    let cols: [&[f64]; C] = std::array::from_fn(|c| &b[(j + c) * n..(j + c + 1) * n]);
    for (k, a_col) in a.chunks_exact(n).enumerate() {
        // Bounds-checked: each load below reads 4 entries inside `ak`.
        let ak = &a_col[i..i + 4 * W];
        let lanes: [__m256d; W] = std::array::from_fn(|w| {
            // SAFETY: `ak` has 4 W entries; this reads entries 4w..4w + 4.
            unsafe { _mm256_loadu_pd(ak[4 * w..].as_ptr()) }
        });
        for (acc_c, col) in acc.iter_mut().zip(&cols) {
            let bk = _mm256_set1_pd(col[k]);
            for (x, lane) in acc_c.iter_mut().zip(&lanes) {
                *x = _mm256_add_pd(*x, _mm256_mul_pd(*lane, bk));
            }
        }
    }
    // Negation flips the sign bit alone, as `-x` (`0 − x` would give +0 for +0).
    let sign = _mm256_set1_pd(-0.0);
    for (c, acc_c) in acc.iter().enumerate() {
        let at = (j + c) * n + i;
        let dst = &mut out[at..at + 4 * W];
        for (w, x) in acc_c.iter().enumerate() {
            let d = &mut dst[4 * w..4 * w + 4];
            // SAFETY: `d` has 4 entries.
            unsafe { _mm256_storeu_pd(d.as_mut_ptr(), _mm256_xor_pd(*x, sign)) };
        }
    }
}

/// The same entries as [`neg_mul_avx2`], 16 or 8 rows to a block in
/// 512-bit registers (the rows left over by the AVX2 and portable blocks).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2")]
fn neg_mul_avx512(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b, out) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    by_columns!(n, |j, C| {
        let mut i = 0;
        while i + 16 <= n {
            block_avx512::<C, 2>(a, b, n, i, j, out);
            i += 16;
        }
        if i + 8 <= n {
            block_avx512::<C, 1>(a, b, n, i, j, out);
            i += 8;
        }
        if i + 4 <= n {
            block_avx2::<C, 1>(a, b, n, i, j, out);
            i += 4;
        }
        if i < n {
            rows::<C>(a, b, n, i, j, out);
        }
    });
}

/// [`block`] with `R = 8 W` rows held in `W` 512-bit registers per column.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
fn block_avx512<const C: usize, const W: usize>(
    a: &[f64],
    b: &[f64],
    n: usize,
    i: usize,
    j: usize,
    out: &mut [f64],
) {
    use std::arch::x86_64::{
        __m512d, _mm512_add_pd, _mm512_castpd_si512, _mm512_castsi512_pd, _mm512_loadu_pd,
        _mm512_mul_pd, _mm512_set1_epi64, _mm512_set1_pd, _mm512_setzero_pd, _mm512_storeu_pd,
        _mm512_xor_si512,
    };
    let mut acc: [[__m512d; W]; C] = [[_mm512_setzero_pd(); W]; C];
    let cols: [&[f64]; C] = std::array::from_fn(|c| &b[(j + c) * n..(j + c + 1) * n]);
    for (k, a_col) in a.chunks_exact(n).enumerate() {
        // Bounds-checked: each load below reads 8 entries inside `ak`.
        let ak = &a_col[i..i + 8 * W];
        let lanes: [__m512d; W] = std::array::from_fn(|w| {
            // SAFETY: `ak` has 8 W entries; this reads entries 8w..8w + 8.
            unsafe { _mm512_loadu_pd(ak[8 * w..].as_ptr()) }
        });
        for (acc_c, col) in acc.iter_mut().zip(&cols) {
            let bk = _mm512_set1_pd(col[k]);
            for (x, lane) in acc_c.iter_mut().zip(&lanes) {
                *x = _mm512_add_pd(*x, _mm512_mul_pd(*lane, bk));
            }
        }
    }
    // Negation flips the sign bit alone, as `-x`.
    let sign = _mm512_set1_epi64(i64::MIN);
    for (c, acc_c) in acc.iter().enumerate() {
        let at = (j + c) * n + i;
        let dst = &mut out[at..at + 8 * W];
        for (w, x) in acc_c.iter().enumerate() {
            let d = &mut dst[8 * w..8 * w + 8];
            let negated = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(*x), sign));
            // SAFETY: `d` has 8 entries.
            unsafe { _mm512_storeu_pd(d.as_mut_ptr(), negated) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An n x n matrix from a fixed linear congruential sequence, entries in
    /// (−1, 1), symmetric if asked, with column `zero` set to zeros.
    fn matrix(n: usize, seed: u64, symmetric: bool, zero: Option<usize>) -> DMatrix<f64> {
        let mut unit = crate::math::test_sequence(seed);
        let mut next = || unit() * 2.0 - 1.0;
        let mut m = DMatrix::from_fn(n, n, |_, _| next());
        if symmetric {
            m = &m + m.transpose();
        }
        if let Some(c) = zero {
            m.column_mut(c).fill(0.0);
        }
        m
    }

    /// Each entry is the ordered sum of its products, whatever its block:
    /// equal to the bit to the sum formed entry by entry, on either path
    /// (sizes cover every remainder of the 8- and 4-row and 4-column blocks;
    /// a zero column of B checks the sign of zero entries).
    #[test]
    fn every_entry_is_its_ordered_sum_on_both_paths() {
        for n in (1..=21).chain([30, 33, 47, 70]) {
            let a = matrix(n, n as u64, true, None);
            let b = matrix(n, 50 + n as u64, false, Some(n / 2));
            let want = DMatrix::from_fn(n, n, |i, c| {
                let mut s = 0.0;
                for k in 0..n {
                    s += a[(k, i)] * b[(k, c)];
                }
                -s
            });
            let bits = |m: &DMatrix<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let mut out = DMatrix::from_element(n, n, f64::NAN);
            neg_mul_portable(&a, &b, &mut out);
            assert_eq!(bits(&out), bits(&want), "n {n}: portable");
            let mut out = DMatrix::from_element(n, n, f64::NAN);
            neg_mul_symmetric(&a, &b, &mut out);
            assert_eq!(bits(&out), bits(&want), "n {n}: dispatched");
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                let mut out = DMatrix::from_element(n, n, f64::NAN);
                // SAFETY: AVX2 detected just above.
                unsafe { neg_mul_avx2(&a, &b, &mut out) };
                assert_eq!(bits(&out), bits(&want), "n {n}: AVX2");
            } else {
                eprintln!("this CPU has no AVX2: only the portable path was run");
            }
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx2")
            {
                let mut out = DMatrix::from_element(n, n, f64::NAN);
                // SAFETY: AVX-512F and AVX2 detected just above.
                unsafe { neg_mul_avx512(&a, &b, &mut out) };
                assert_eq!(bits(&out), bits(&want), "n {n}: AVX-512");
            } else {
                eprintln!("this CPU has no AVX-512F: its path was not run");
            }
            // And it is −A B.
            assert!((&out + &a * &b).amax() <= 1e-14 * (n as f64), "n {n}");
        }
    }
}
