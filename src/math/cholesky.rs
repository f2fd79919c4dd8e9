//! Dense Cholesky factorization `M = Uᵀ U` into a caller's buffer and the
//! solve of `M x = b`, for systems of any size (the workspace holds `U`;
//! `M⁻¹` from the factor is in [`super::spd_inverse`]).
//!
//! On an x86-64 CPU with AVX2 (detected at run time) the factorization
//! runs the same arithmetic in 256-bit registers:
//! every sum keeps its order and every product and sum is rounded as in the
//! portable code (no fused multiply-add), so the results are the same bits
//! on every CPU (up to the payload of a NaN); only more lanes go at once. The unit tests below compare
//! the two paths bit for bit.

use nalgebra::DMatrix;

use super::PIVOT_RTOL;

/// Cholesky factor `M = Uᵀ U` of the upper triangle of `m` (column-major,
/// so every inner product below runs over contiguous column prefixes).
///
/// A pivot that is not positive, or tiny against the diagonal entry it came
/// from (the speed is numerically dependent on earlier ones), is reported as
/// `(index, pivot)`; the caller names the speed.
pub(crate) fn cholesky_in_place(
    m: &DMatrix<f64>,
    u: &mut DMatrix<f64>,
) -> Result<(), (usize, f64)> {
    factor(m, u, None)
}

/// [`cholesky_in_place`] with `scratch` (at least 4 n entries) for the
/// rows of each panel of four columns, one vector register a row: the same
/// sums, the same bits, fewer waits.
pub(crate) fn cholesky_in_place_with(
    m: &DMatrix<f64>,
    u: &mut DMatrix<f64>,
    scratch: &mut [f64],
) -> Result<(), (usize, f64)> {
    factor(m, u, Some(scratch))
}

fn factor(
    m: &DMatrix<f64>,
    u: &mut DMatrix<f64>,
    panel: Option<&mut [f64]>,
) -> Result<(), (usize, f64)> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (detected just above), the one
        // requirement of calling a `target_feature(enable = "avx2")` function.
        return unsafe { cholesky_avx2(m, u, panel) };
    }
    cholesky_kernel(m, u, panel, panel_rows_portable)
}

/// [`cholesky_kernel`] compiled for AVX2: its dot products keep their four
/// partial sums (now one register) and a panel's row is one register
/// ([`panel_rows_avx2`]), so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn cholesky_avx2(
    m: &DMatrix<f64>,
    u: &mut DMatrix<f64>,
    panel: Option<&mut [f64]>,
) -> Result<(), (usize, f64)> {
    // SAFETY: this function runs only where the CPU has AVX2.
    cholesky_kernel(m, u, panel, |done, m, n, j0, rows| unsafe {
        panel_rows_avx2(done, m, n, j0, rows)
    })
}

/// Columns factored together (a panel): their entries are independent
/// chains of a dot product and a division, which the CPU overlaps, where one
/// column alone waits on each division before the next dot product.
const BLOCK: usize = 4;

/// The rows `0..j0` of the columns `j0..j0 + 4` of U into `panel` (row i at
/// `4i..4i + 4`), from the finished columns in `done`:
/// `u_i,j = (m_ij − dot(u_·i[..i], u_·j[..i])) / u_ii`, each sum as
/// [`dot`] forms it (four partial sums by k mod 4, the rest from −0 in
/// order).
#[inline(always)]
fn panel_rows_portable(done: &[f64], m: &[f64], n: usize, j0: usize, panel: &mut [f64]) {
    for i in 0..j0 {
        let col_i = &done[i * n..i * n + i + 1];
        let body = i - i % 4;
        for l in 0..BLOCK {
            let mut s = [0.0; 4];
            for k in (0..body).step_by(4) {
                for (q, s_q) in s.iter_mut().enumerate() {
                    *s_q += col_i[k + q] * panel[4 * (k + q) + l];
                }
            }
            let tail = (body..i).fold(-0.0, |t, k| t + col_i[k] * panel[4 * k + l]);
            let d = ((s[0] + s[2]) + (s[1] + s[3])) + tail;
            panel[4 * i + l] = (m[(j0 + l) * n + i] - d) / col_i[i];
        }
    }
}

/// [`panel_rows_portable`] with a row of the panel in one 256-bit register.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn panel_rows_avx2(done: &[f64], m: &[f64], n: usize, j0: usize, panel: &mut [f64]) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set_pd,
        _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd,
    };
    for i in 0..j0 {
        let col_i = &done[i * n..i * n + i + 1];
        let body = i - i % 4;
        let (above, row) = panel.split_at_mut(4 * i);
        let load = |k: usize| {
            let r = &above[4 * k..4 * k + 4];
            // SAFETY: `r` has 4 entries.
            unsafe { _mm256_loadu_pd(r.as_ptr()) }
        };
        let mut s = [_mm256_setzero_pd(); 4];
        for k in (0..body).step_by(4) {
            for (q, s_q) in s.iter_mut().enumerate() {
                *s_q = _mm256_add_pd(
                    *s_q,
                    _mm256_mul_pd(_mm256_set1_pd(col_i[k + q]), load(k + q)),
                );
            }
        }
        let mut tail = _mm256_set1_pd(-0.0);
        for (k, &c) in (body..i).zip(&col_i[body..i]) {
            tail = _mm256_add_pd(tail, _mm256_mul_pd(_mm256_set1_pd(c), load(k)));
        }
        let d = _mm256_add_pd(
            _mm256_add_pd(_mm256_add_pd(s[0], s[2]), _mm256_add_pd(s[1], s[3])),
            tail,
        );
        let b = _mm256_set_pd(
            m[(j0 + 3) * n + i],
            m[(j0 + 2) * n + i],
            m[(j0 + 1) * n + i],
            m[j0 * n + i],
        );
        let v = _mm256_div_pd(_mm256_sub_pd(b, d), _mm256_set1_pd(col_i[i]));
        // SAFETY: `row` has at least 4 entries (the panel holds j0 > i rows).
        unsafe { _mm256_storeu_pd(row[..4].as_mut_ptr(), v) };
    }
}

#[inline(always)]
fn cholesky_kernel(
    m: &DMatrix<f64>,
    u: &mut DMatrix<f64>,
    mut panel: Option<&mut [f64]>,
    panel_rows: impl Fn(&[f64], &[f64], usize, usize, &mut [f64]),
) -> Result<(), (usize, f64)> {
    let n = m.nrows();
    let m = m.as_slice();
    let u = u.as_mut_slice();
    let mut j0 = 0;
    while j0 < n {
        let w = BLOCK.min(n - j0);
        let (done, rest) = u.split_at_mut(j0 * n);
        for x in 0..w {
            let j = j0 + x;
            rest[x * n..x * n + j + 1].copy_from_slice(&m[j * n..j * n + j + 1]);
        }
        // Rows of the finished columns: each entry as in a column alone,
        // u_ij = (m_ij − Σ_{k<i} u_ki u_kj) / u_ii.
        match panel.as_deref_mut() {
            Some(panel) if w == BLOCK && panel.len() >= BLOCK * j0 => {
                let panel = &mut panel[..BLOCK * j0];
                panel_rows(done, m, n, j0, panel);
                for x in 0..w {
                    for i in 0..j0 {
                        rest[x * n + i] = panel[BLOCK * i + x];
                    }
                }
            }
            _ => {
                for i in 0..j0 {
                    let col_i = &done[i * n..i * n + i + 1];
                    for x in 0..w {
                        let col_j = &mut rest[x * n..x * n + i + 1];
                        col_j[i] = (col_j[i] - dot(&col_i[..i], &col_j[..i])) / col_i[i];
                    }
                }
            }
        }
        // Within the block, column by column: each needs the pivots before it.
        for x in 0..w {
            let j = j0 + x;
            let (block_done, block_rest) = rest.split_at_mut(x * n);
            let col_j = &mut block_rest[..=j];
            for y in 0..x {
                let i = j0 + y;
                let col_i = &block_done[y * n..y * n + i + 1];
                col_j[i] = (col_j[i] - dot(&col_i[..i], &col_j[..i])) / col_i[i];
            }
            let pivot = col_j[j] - dot(&col_j[..j], &col_j[..j]);
            if pivot.is_nan() || pivot <= PIVOT_RTOL * m[j * n + j].abs() {
                return Err((j, pivot));
            }
            col_j[j] = pivot.sqrt();
        }
        j0 += w;
    }
    Ok(())
}

/// Solves `Uᵀ U x = b` in place (`x` holds `b` on entry).
pub(crate) fn solve_in_place(u: &DMatrix<f64>, x: &mut [f64]) {
    let n = x.len();
    let u = u.as_slice();
    for i in 0..n {
        let col = &u[i * n..i * n + i + 1];
        let dot: f64 = col[..i].iter().zip(&x[..i]).map(|(a, b)| a * b).sum();
        x[i] = (x[i] - dot) / col[i];
    }
    for i in (0..n).rev() {
        let col = &u[i * n..i * n + i + 1];
        x[i] /= col[i];
        let xi = x[i];
        for (xk, ukj) in x[..i].iter_mut().zip(&col[..i]) {
            *xk -= ukj * xi;
        }
    }
}

/// `Σ a_i b_i` in four interleaved partial sums (independent chains, so the
/// loop pipelines and vectorizes; the order of the additions differs from a
/// left-to-right sum by round-off only).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[2]) + (s[1] + s[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::math::test_spd as spd;

    fn bits(m: &DMatrix<f64>) -> Vec<u64> {
        m.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn factor_and_solve_are_right() {
        for n in 1..=21 {
            let m = spd(n, n as u64);
            let mut u = DMatrix::zeros(n, n);
            cholesky_in_place(&m, &mut u).unwrap();
            let ut = DMatrix::from_fn(n, n, |i, j| if i <= j { u[(i, j)] } else { 0.0 });
            let norm = m.amax();
            assert!(
                (ut.transpose() * &ut - &m).amax() <= 1e-14 * norm,
                "n {n}: Uᵀ U"
            );
            let inv = m.clone().try_inverse().unwrap();
            let mut x: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
            let rhs = DMatrix::from_column_slice(n, 1, &x);
            solve_in_place(&u, &mut x);
            let r = &m * DMatrix::from_column_slice(n, 1, &x) - rhs;
            assert!(r.amax() <= 1e-13 * norm * inv.amax(), "n {n}: solve");
        }
    }

    #[test]
    fn failing_pivots_are_reported() {
        // Indefinite: the second pivot is 1 − 4 < 0.
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let mut u = DMatrix::zeros(2, 2);
        assert_eq!(cholesky_in_place(&m, &mut u).map_err(|e| e.0), Err(1));
        // Singular to round-off: the pivot is tiny against its diagonal.
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0 + 1e-15]);
        assert_eq!(cholesky_in_place(&m, &mut u).map_err(|e| e.0), Err(1));
        // The test is against the pivot's own diagonal entry, not 1 nor
        // another entry: pivot 1e-12 of a diagonal 100 (10⁻¹⁴ of it) fails;
        // against an off-diagonal 1 or with 10⁻¹³ / 100 it would pass.
        let m = DMatrix::from_row_slice(2, 2, &[1e-2, 1.0, 1.0, 100.0 + 1e-12]);
        assert_eq!(cholesky_in_place(&m, &mut u).map_err(|e| e.0), Err(1));
        // And a pivot well above the bound passes: 10⁻⁹ of 100.
        let m = DMatrix::from_row_slice(2, 2, &[1e-2, 1.0, 1.0, 100.0 + 1e-7]);
        assert!(cholesky_in_place(&m, &mut u).is_ok());
        let m = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(cholesky_in_place(&m, &mut u.columns(0, 1).into_owned()).is_err());
    }

    /// The column-at-a-time factor (the kernel before [`BLOCK`]): the
    /// blocked kernel must give its bits, each entry's sums being the same.
    fn unblocked(m: &DMatrix<f64>) -> DMatrix<f64> {
        let n = m.nrows();
        let mut u = DMatrix::zeros(n, n);
        for j in 0..n {
            for i in 0..=j {
                u[(i, j)] = m[(i, j)];
            }
            for i in 0..j {
                let s = dot(
                    &u.as_slice()[i * n..i * n + i],
                    &u.as_slice()[j * n..j * n + i],
                );
                u[(i, j)] = (u[(i, j)] - s) / u[(i, i)];
            }
            let s = dot(
                &u.as_slice()[j * n..j * n + j],
                &u.as_slice()[j * n..j * n + j],
            );
            u[(j, j)] = (u[(j, j)] - s).sqrt();
        }
        u
    }

    #[test]
    fn blocked_columns_change_no_bit() {
        for n in (1..=21).chain([31, 64, 70]) {
            let m = spd(n, 3 * n as u64 + 1);
            let u0 = unblocked(&m);
            let mut u = DMatrix::zeros(n, n);
            cholesky_in_place(&m, &mut u).unwrap();
            let upper = |a: &DMatrix<f64>| -> Vec<u64> {
                (0..n)
                    .flat_map(|j| (0..=j).map(move |i| (i, j)))
                    .map(|(i, j)| a[(i, j)].to_bits())
                    .collect()
            };
            assert_eq!(upper(&u), upper(&u0), "n {n}: factor");
            let mut scratch = vec![f64::NAN; 4 * n];
            let mut u2 = DMatrix::zeros(n, n);
            cholesky_in_place_with(&m, &mut u2, &mut scratch).unwrap();
            assert_eq!(upper(&u2), upper(&u0), "n {n}: panels");
            // Scratch too short for the later panels: those take the dot
            // products instead, the same bits, no panic.
            let mut short = vec![f64::NAN; 4];
            let mut u3 = DMatrix::zeros(n, n);
            cholesky_in_place_with(&m, &mut u3, &mut short).unwrap();
            assert_eq!(upper(&u3), upper(&u0), "n {n}: short scratch");
        }
    }

    /// The AVX2 path and the portable kernels give the same bits.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn wide_registers_change_no_bit() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("skipped: this CPU has no AVX2, only the portable path runs");
            return;
        }
        for n in (1..=21).chain([33, 70]) {
            let m = spd(n, 7 * n as u64);
            let (mut u1, mut u2) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            cholesky_kernel(&m, &mut u1, None, panel_rows_portable).unwrap();
            // SAFETY: AVX2 detected above.
            unsafe { cholesky_avx2(&m, &mut u2, None) }.unwrap();
            assert_eq!(bits(&u1), bits(&u2), "n {n}: factor");
            let mut scratch = vec![f64::NAN; 4 * n];
            let (mut u3, mut u4) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            cholesky_kernel(&m, &mut u3, Some(&mut scratch), panel_rows_portable).unwrap();
            // SAFETY: AVX2 detected above.
            unsafe { cholesky_avx2(&m, &mut u4, Some(&mut scratch)) }.unwrap();
            assert_eq!(bits(&u1), bits(&u3), "n {n}: panels");
            assert_eq!(bits(&u1), bits(&u4), "n {n}: panels, AVX2");
        }
    }
}
