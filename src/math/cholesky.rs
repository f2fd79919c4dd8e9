//! Dense Cholesky factorization `M = Uᵀ U` into a caller's buffer and the
//! solve of `M x = b`, for systems of any size (the workspace holds `U`).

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
    let n = m.nrows();
    let m = m.as_slice();
    let u = u.as_mut_slice();
    for j in 0..n {
        let (done, rest) = u.split_at_mut(j * n);
        let col_j = &mut rest[..=j];
        col_j.copy_from_slice(&m[j * n..j * n + j + 1]);
        for i in 0..j {
            let col_i = &done[i * n..i * n + i + 1];
            let dot: f64 = col_i[..i].iter().zip(&col_j[..i]).map(|(a, b)| a * b).sum();
            col_j[i] = (col_j[i] - dot) / col_i[i];
        }
        let pivot = col_j[j] - col_j[..j].iter().map(|x| x * x).sum::<f64>();
        if pivot.is_nan() || pivot <= PIVOT_RTOL * m[j * n + j].abs() {
            return Err((j, pivot));
        }
        col_j[j] = pivot.sqrt();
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

/// `M⁻¹ = U⁻¹ U⁻ᵀ` from the factor `u` of [`cholesky_in_place`]: writes
/// `Y = U⁻ᵀ` (lower triangular; its strict upper triangle zeroed) into `y`
/// and the whole symmetric `M⁻¹ = Yᵀ Y` into `inverse`, in about n³/3
/// multiply-adds (against 2 n³ for n solves with the unit vectors).
pub(crate) fn inverse_in_place(u: &DMatrix<f64>, y: &mut DMatrix<f64>, inverse: &mut DMatrix<f64>) {
    let n = u.nrows();
    let (u, ys) = (u.as_slice(), y.as_mut_slice());
    // Uᵀ Y = 1, column j from row j down: y_jj = 1/U_jj,
    // y_ij = −(Σ_{j≤k<i} U_ki y_kj)/U_ii (column i of U is contiguous).
    for j in 0..n {
        let col = &mut ys[j * n..(j + 1) * n];
        col[..j].fill(0.0);
        col[j] = 1.0 / u[j * n + j];
        for i in j + 1..n {
            let ui = &u[i * n..i * n + i];
            col[i] = -dot(&ui[j..i], &col[j..i]) / u[i * n + i];
        }
    }
    // (M⁻¹)_ij = Σ_{k ≥ max(i, j)} Y_ki Y_kj.
    let inv = inverse.as_mut_slice();
    for j in 0..n {
        for i in 0..=j {
            let v = dot(&ys[i * n + j..(i + 1) * n], &ys[j * n + j..(j + 1) * n]);
            inv[j * n + i] = v;
            inv[i * n + j] = v;
        }
    }
}

/// `out = −A B` for column-major n x n matrices, `A` symmetric (no allocation: the
/// matrix-multiply crates behind `DMatrix::gemm` allocate packing buffers).
/// Blocks of 4 x 4 entries of `out` are summed in registers over k (each
/// step: 4 contiguous entries of a column of `A` times 4 entries of `B`),
/// so every entry of `A` loaded serves four columns; the edges go entry by
/// entry, as dot products of columns (`A`'s row i is its column i).
pub(crate) fn neg_mul_symmetric(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    let (a, b, out) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    let (n4, m4) = (n - n % 4, n - n % 4);
    for j in (0..m4).step_by(4) {
        let (b0, b1, b2, b3) = (
            &b[j * n..(j + 1) * n],
            &b[(j + 1) * n..(j + 2) * n],
            &b[(j + 2) * n..(j + 3) * n],
            &b[(j + 3) * n..(j + 4) * n],
        );
        for i in (0..n4).step_by(4) {
            let mut acc = [[0.0f64; 4]; 4];
            for k in 0..n {
                let ak = &a[k * n + i..k * n + i + 4];
                let bk = [b0[k], b1[k], b2[k], b3[k]];
                for (c, acc_c) in acc.iter_mut().enumerate() {
                    for r in 0..4 {
                        acc_c[r] += ak[r] * bk[c];
                    }
                }
            }
            for (c, acc_c) in acc.iter().enumerate() {
                for r in 0..4 {
                    out[(j + c) * n + i + r] = -acc_c[r];
                }
            }
        }
        for c in j..j + 4 {
            for i in n4..n {
                out[c * n + i] = -edge(a, b, n, i, c);
            }
        }
    }
    for c in m4..n {
        for i in 0..n {
            out[c * n + i] = -edge(a, b, n, i, c);
        }
    }
}

/// `(A B)_ic` for a symmetric `A`.
#[inline(always)]
fn edge(a: &[f64], b: &[f64], n: usize, i: usize, c: usize) -> f64 {
    dot(&a[i * n..(i + 1) * n], &b[c * n..(c + 1) * n])
}
