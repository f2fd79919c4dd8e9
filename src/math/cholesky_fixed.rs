//! Cholesky factorization and solve of a small dense system whose size is a
//! compile-time constant: the whole factor lives on the stack and every loop
//! unrolls (the common case: a free base and a few joints).

use super::PIVOT_RTOL;

/// Cholesky `M = Uᵀ U` of the upper triangle of the column-major `m` (N x N)
/// and the solve of `M x = b` in place, on the stack. Errors give the failing
/// pivot's index and value.
pub(crate) fn solve_fixed<const N: usize>(m: &[f64], x: &mut [f64]) -> Result<(), (usize, f64)> {
    // u[j][i] = U[i][j]: column j of U, rows 0..=j.
    let mut u = [[0.0f64; N]; N];
    // Reciprocals of the diagonal: N divisions instead of N (N + 3) / 2.
    let mut inv = [0.0f64; N];
    for j in 0..N {
        for i in 0..j {
            let dot = dot_prefix(&u[i], &u[j], i);
            u[j][i] = (m[j * N + i] - dot) * inv[i];
        }
        let pivot = m[j * N + j] - dot_prefix(&u[j], &u[j], j);
        if pivot.is_nan() || pivot <= PIVOT_RTOL * m[j * N + j].abs() {
            return Err((j, pivot));
        }
        u[j][j] = pivot.sqrt();
        inv[j] = 1.0 / u[j][j];
    }
    let mut y = [0.0f64; N];
    y.copy_from_slice(&x[..N]);
    for i in 0..N {
        y[i] = (y[i] - dot_prefix(&u[i], &y, i)) * inv[i];
    }
    for i in (0..N).rev() {
        y[i] *= inv[i];
        let yi = y[i];
        for (yk, uik) in y[..i].iter_mut().zip(&u[i][..i]) {
            *yk -= uik * yi;
        }
    }
    x[..N].copy_from_slice(&y);
    Ok(())
}

/// `Σ_{k < n} a_k b_k`.
#[inline(always)]
fn dot_prefix(a: &[f64], b: &[f64], n: usize) -> f64 {
    a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum()
}
