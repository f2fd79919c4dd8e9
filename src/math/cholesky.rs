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
