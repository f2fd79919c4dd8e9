//! `M⁻¹ = U⁻¹ U⁻ᵀ` from the Cholesky factor `M = Uᵀ U` of
//! [`super::cholesky::cholesky_in_place`], for the derivatives of du/dt
//! (`∂(du/dt)/∂τ = M⁻¹` and the products `−M⁻¹ ∂τ/∂x`), in about n³/3
//! multiply-adds.
//!
//! `Y = U⁻ᵀ` (lower triangular) is formed in panels of four columns, each
//! row of a panel one vector of four lanes (one per column):
//!
//! ```text
//! Y_jj = 1 / U_jj,   Y_ij = −(Σ_{j0 ≤ k < i} U_ki Y_kj) / U_ii   (i > j),
//! ```
//!
//! with `j0` the panel's first column (`Y_kj = 0` for `k < j`, so the extra
//! terms are exact zeros) and the sum in four partial sums by
//! `(k − j0) mod 4`, then the remainder in order. Then
//! `(M⁻¹)_ij = Σ_{k ≥ j0} Y_ki Y_kj` for the panels of i and j (`i0 ≤ j0`),
//! summed in order of k: 4 x 4 blocks of outer products of panel rows.
//! A sum that starts with exact zeros has the value of the one that starts
//! at its first non-zero term, so no entry depends on its panel. The
//! vector code (AVX2, detected at run time) and the portable code do the
//! same operations lane by lane: the same bits (tested below). Where
//! column-by-column dot products wait on each other, these loops keep
//! several independent sums in registers.

use nalgebra::DMatrix;

/// Columns to a panel.
const LANES: usize = 4;

/// The length of the panel buffer for n x n: every panel holds n rows of
/// [`LANES`] (rows above a panel's first column are not read); `None` if
/// it overflows `usize`.
pub(crate) fn panel_len(n: usize) -> Option<usize> {
    n.div_ceil(LANES).checked_mul(LANES)?.checked_mul(n)
}

/// `M⁻¹` (whole, exactly symmetric) into `inverse` from the factor `u`,
/// with `panels` (length [`panel_len`]) as scratch.
pub(crate) fn inverse_from_factor(
    u: &DMatrix<f64>,
    panels: &mut [f64],
    inverse: &mut DMatrix<f64>,
) {
    let n = u.nrows();
    let (u, inv) = (u.as_slice(), inverse.as_mut_slice());
    let panels = &mut panels[..panel_len(n).expect("sized by the caller")];
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (detected just above), the one
        // requirement of calling these `target_feature` functions.
        unsafe {
            inverse_factor_avx2(u, n, panels);
            gram_avx2(panels, n, inv);
        }
        return;
    }
    inverse_factor_portable(u, n, panels);
    gram_portable(panels, n, inv);
}

/// Panel `p`'s row k (columns `4p .. 4p + 4` of `Y`).
#[inline(always)]
fn at(n: usize, p: usize, k: usize) -> usize {
    (p * n + k) * LANES
}

/// Row i of panel p from the rows above it, lane by lane (see the module
/// docs): `−(partial sums + remainder) / U_ii`, then the diagonal lane and
/// the lanes right of it set.
#[inline(always)]
fn finish_row(row: &mut [f64; LANES], u: &[f64], n: usize, p: usize, i: usize) {
    let j0 = p * LANES;
    if i < j0 + LANES {
        let d = i - j0;
        row[d] = 1.0 / u[i * n + i];
        row[d + 1..].fill(0.0);
    }
}

fn inverse_factor_portable(u: &[f64], n: usize, panels: &mut [f64]) {
    for p in 0..n.div_ceil(LANES) {
        let j0 = p * LANES;
        for i in j0..n {
            let col = &u[i * n..i * n + i];
            let len = i - j0;
            let body = len - len % 4;
            let mut row = [0.0; LANES];
            for (l, out) in row.iter_mut().enumerate() {
                let y = |k: usize| panels[at(n, p, k) + l];
                let mut s = [0.0; 4];
                for k in (j0..j0 + body).step_by(4) {
                    for (m, s_m) in s.iter_mut().enumerate() {
                        *s_m += col[k + m] * y(k + m);
                    }
                }
                let mut tail = 0.0;
                for (k, &c) in (j0 + body..i).zip(&col[j0 + body..i]) {
                    tail += c * y(k);
                }
                let sum = ((s[0] + s[2]) + (s[1] + s[3])) + tail;
                *out = -(sum / u[i * n + i]);
            }
            finish_row(&mut row, u, n, p, i);
            panels[at(n, p, i)..at(n, p, i) + LANES].copy_from_slice(&row);
        }
    }
}

/// The 4 x 4 block of `Yᵀ Y` of panels `pi ≤ pj`, summed over rows
/// `k ≥ j0`, written into `inv` (and mirrored), skipping lanes past n.
#[inline(always)]
fn store_block(acc: &[[f64; LANES]; LANES], n: usize, pi: usize, pj: usize, inv: &mut [f64]) {
    let (i0, j0) = (pi * LANES, pj * LANES);
    for (a, acc_a) in acc.iter().enumerate() {
        let i = i0 + a;
        if i >= n {
            break;
        }
        for (b, &v) in acc_a.iter().enumerate() {
            let j = j0 + b;
            if j >= n {
                break;
            }
            inv[j * n + i] = v;
            inv[i * n + j] = v;
        }
    }
}

fn gram_portable(panels: &[f64], n: usize, inv: &mut [f64]) {
    let np = n.div_ceil(LANES);
    for pj in 0..np {
        for pi in 0..=pj {
            let mut acc = [[0.0; LANES]; LANES];
            for k in pj * LANES..n {
                let (yi, yj) = (&panels[at(n, pi, k)..], &panels[at(n, pj, k)..]);
                for (a, acc_a) in acc.iter_mut().enumerate() {
                    for (b, x) in acc_a.iter_mut().enumerate() {
                        *x += yi[a] * yj[b];
                    }
                }
            }
            store_block(&acc, n, pi, pj, inv);
        }
    }
}

/// [`inverse_factor_portable`] in 256-bit registers: a row of a panel is
/// one register, each partial sum its own.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn inverse_factor_avx2(u: &[f64], n: usize, panels: &mut [f64]) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd,
        _mm256_setzero_pd, _mm256_storeu_pd, _mm256_xor_pd,
    };
    let sign = _mm256_set1_pd(-0.0);
    for p in 0..n.div_ceil(LANES) {
        let j0 = p * LANES;
        for i in j0..n {
            let col = &u[i * n..i * n + i];
            let len = i - j0;
            let body = len - len % 4;
            // Rows j0..i of the panel, all written by earlier iterations.
            let rows = &panels[at(n, p, j0)..at(n, p, i)];
            let load = |k: usize| {
                let r = &rows[(k - j0) * LANES..][..LANES];
                // SAFETY: `r` has LANES = 4 entries.
                unsafe { _mm256_loadu_pd(r.as_ptr()) }
            };
            let mut s = [_mm256_setzero_pd(); 4];
            for k in (j0..j0 + body).step_by(4) {
                for (m, s_m) in s.iter_mut().enumerate() {
                    *s_m =
                        _mm256_add_pd(*s_m, _mm256_mul_pd(_mm256_set1_pd(col[k + m]), load(k + m)));
                }
            }
            let mut tail = _mm256_setzero_pd();
            for (k, &c) in (j0 + body..i).zip(&col[j0 + body..i]) {
                tail = _mm256_add_pd(tail, _mm256_mul_pd(_mm256_set1_pd(c), load(k)));
            }
            let sum = _mm256_add_pd(
                _mm256_add_pd(_mm256_add_pd(s[0], s[2]), _mm256_add_pd(s[1], s[3])),
                tail,
            );
            let v = _mm256_xor_pd(_mm256_div_pd(sum, _mm256_set1_pd(u[i * n + i])), sign);
            let mut row = [0.0; LANES];
            // SAFETY: `row` has 4 entries.
            unsafe { _mm256_storeu_pd(row.as_mut_ptr(), v) };
            finish_row(&mut row, u, n, p, i);
            panels[at(n, p, i)..at(n, p, i) + LANES].copy_from_slice(&row);
        }
    }
}

/// [`gram_portable`] in 256-bit registers: row a of a block is one
/// register, `acc_a += Y_k,(i0+a) · (Y_k,j0 … Y_k,j0+3)`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn gram_avx2(panels: &[f64], n: usize, inv: &mut [f64]) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd,
    };
    let np = n.div_ceil(LANES);
    for pj in 0..np {
        for pi in 0..=pj {
            let mut acc = [_mm256_setzero_pd(); LANES];
            let j0 = pj * LANES;
            let (yi, yj) = (
                &panels[at(n, pi, j0)..at(n, pi, n)],
                &panels[at(n, pj, j0)..at(n, pj, n)],
            );
            for (ri, rj) in yi.chunks_exact(LANES).zip(yj.chunks_exact(LANES)) {
                // SAFETY: `rj` has LANES = 4 entries.
                let y = unsafe { _mm256_loadu_pd(rj.as_ptr()) };
                for (acc_a, &x) in acc.iter_mut().zip(ri) {
                    *acc_a = _mm256_add_pd(*acc_a, _mm256_mul_pd(_mm256_set1_pd(x), y));
                }
            }
            let mut out = [[0.0; LANES]; LANES];
            for (o, a) in out.iter_mut().zip(&acc) {
                // SAFETY: `o` has 4 entries.
                unsafe { _mm256_storeu_pd(o.as_mut_ptr(), *a) };
            }
            store_block(&out, n, pi, pj, inv);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::cholesky::cholesky_in_place;

    use crate::math::test_spd as spd;

    fn inverse(m: &DMatrix<f64>, wide: bool) -> DMatrix<f64> {
        let n = m.nrows();
        let mut u = DMatrix::zeros(n, n);
        cholesky_in_place(m, &mut u).unwrap();
        let mut panels = vec![f64::NAN; panel_len(n).unwrap()];
        let mut inv = DMatrix::from_element(n, n, f64::NAN);
        if wide {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: the callers check AVX2.
            unsafe {
                inverse_factor_avx2(u.as_slice(), n, &mut panels);
                gram_avx2(&panels, n, inv.as_mut_slice());
            }
        } else {
            inverse_factor_portable(u.as_slice(), n, &mut panels);
            gram_portable(&panels, n, inv.as_mut_slice());
        }
        inv
    }

    #[test]
    fn the_inverse_inverts() {
        for n in (0..=21).chain([40, 70]) {
            let m = spd(n, 5 * n as u64 + 2);
            let inv = inverse(&m, false);
            let cond = m.amax().max(1.0) * inv.amax();
            let eye = DMatrix::<f64>::identity(n, n);
            assert!((&inv * &m - &eye).amax() <= 1e-14 * cond, "n {n}: M⁻¹ M");
            assert_eq!(inv, inv.transpose(), "n {n}: exactly symmetric");
            let mut dispatched = DMatrix::from_element(n, n, f64::NAN);
            let mut u = DMatrix::zeros(n, n);
            cholesky_in_place(&m, &mut u).unwrap();
            let mut panels = vec![f64::NAN; panel_len(n).unwrap()];
            inverse_from_factor(&u, &mut panels, &mut dispatched);
            assert_eq!(dispatched, inv, "n {n}: dispatched");
        }
    }

    /// Each entry of `Y` and of `M⁻¹` against its defining sum formed
    /// entry by entry in the stated order (bits), and a zero block: exact.
    #[test]
    fn every_entry_is_its_stated_sum() {
        for n in [1, 3, 4, 5, 9, 13] {
            let m = spd(n, n as u64 + 40);
            let mut u = DMatrix::zeros(n, n);
            cholesky_in_place(&m, &mut u).unwrap();
            let mut y = DMatrix::<f64>::zeros(n, n);
            for j in 0..n {
                let j0 = j / LANES * LANES;
                y[(j, j)] = 1.0 / u[(j, j)];
                for i in j + 1..n {
                    let term = |k: usize| u[(k, i)] * y[(k, j)];
                    let len = i - j0;
                    let body = len - len % 4;
                    let mut s = [0.0; 4];
                    for k in (j0..j0 + body).step_by(4) {
                        for (q, s_q) in s.iter_mut().enumerate() {
                            *s_q += term(k + q);
                        }
                    }
                    let tail = (j0 + body..i).fold(0.0, |t, k| t + term(k));
                    y[(i, j)] = -((((s[0] + s[2]) + (s[1] + s[3])) + tail) / u[(i, i)]);
                }
            }
            let want = DMatrix::from_fn(n, n, |i, j| {
                (i.max(j)..n).fold(0.0, |s, k| s + y[(k, i)] * y[(k, j)])
            });
            let got = inverse(&m, false);
            let bits = |a: &DMatrix<f64>| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&got), bits(&want), "n {n}");
        }
    }

    /// The AVX2 path and the portable one give the same bits.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn wide_registers_change_no_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: this CPU has no AVX2, only the portable path runs");
            return;
        }
        let bits = |a: &DMatrix<f64>| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for n in (1..=21).chain([33, 70]) {
            let m = spd(n, 13 * n as u64);
            assert_eq!(bits(&inverse(&m, false)), bits(&inverse(&m, true)), "n {n}");
        }
    }
}
