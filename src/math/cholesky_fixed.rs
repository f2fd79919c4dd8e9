//! Cholesky factorization and solve of a small dense system whose size is a
//! compile-time constant: the whole factor lives on the stack and every loop
//! unrolls (the common case: a free base and a few joints).

use super::PIVOT_RTOL;

/// Cholesky `M = Uᵀ U` of the upper triangle of the column-major `m` (N x N)
/// and the solve of `M x = b` in place, on the stack. Errors give the failing
/// pivot's index and value.
pub(crate) fn solve_fixed<const N: usize>(m: &[f64], x: &mut [f64]) -> Result<(), (usize, f64)> {
    let mut y = [0.0f64; N];
    y.copy_from_slice(&x[..N]);
    factor_solve(|i, j| m[j * N + i], |j| m[j * N + j], &mut y)?;
    x[..N].copy_from_slice(&y);
    Ok(())
}

/// [`solve_fixed`] for a mass matrix whose first three speeds are a free
/// root's translations, `M = [[m 1, B], [Bᵀ, D]]` (N = 3 + R): the
/// translations are eliminated first, in closed form,
///
/// ```text
/// (D − Bᵀ B / m) x_r = b_r − Bᵀ b_t / m,     x_t = (b_t − B x_r) / m,
/// ```
///
/// and the Cholesky runs on the R x R Schur complement: the same pivots as
/// the Cholesky of M (the first three are `m`), with a third of its
/// operations at N = 7. The pivot test compares each pivot with the
/// diagonal entry of M it came from, as [`solve_fixed`] does.
pub(crate) fn solve_fixed_free_root<const N: usize, const R: usize>(
    m: &[f64],
    x: &mut [f64],
) -> Result<(), (usize, f64)> {
    debug_assert_eq!(N, R + 3);
    let mass = m[0];
    // The block this relies on, as `free_root::mass_block` writes it.
    debug_assert!((0..3).all(|j| (0..=j).all(|i| m[j * N + i] == if i == j { mass } else { 0.0 })));
    if mass.is_nan() || mass <= PIVOT_RTOL * mass.abs() {
        return Err((0, mass));
    }
    let inv_mass = 1.0 / mass;
    // b[j] = column j of B (the rows of the translations), j < R.
    let mut b = [[0.0f64; 3]; R];
    let mut s = [[0.0f64; R]; R];
    for j in 0..R {
        let column = &m[(3 + j) * N..(3 + j) * N + 4 + j];
        b[j].copy_from_slice(&column[..3]);
        for i in 0..=j {
            let btb = b[i][0] * b[j][0] + b[i][1] * b[j][1] + b[i][2] * b[j][2];
            s[j][i] = column[3 + i] - btb * inv_mass;
        }
    }
    let b_t = [x[0], x[1], x[2]];
    let mut y = [0.0f64; R];
    for (j, yj) in y.iter_mut().enumerate() {
        let bj = &b[j];
        *yj = x[3 + j] - (bj[0] * b_t[0] + bj[1] * b_t[1] + bj[2] * b_t[2]) * inv_mass;
    }
    factor_solve(|i, j| s[j][i], |j| m[(3 + j) * N + 3 + j], &mut y)
        .map_err(|(i, p)| (3 + i, p))?;
    for i in 0..3 {
        let bx: f64 = b.iter().zip(&y).map(|(bj, yj)| bj[i] * yj).sum();
        x[i] = (b_t[i] - bx) * inv_mass;
    }
    x[3..N].copy_from_slice(&y);
    Ok(())
}

/// Cholesky `A = Uᵀ U` of the upper triangle of `A` (`a(i, j)`, i ≤ j) and
/// the solve of `A y = b` in place of `y`. The pivot of row j fails when it
/// is NaN or at most [`PIVOT_RTOL`] `|diagonal(j)|`.
#[inline(always)]
fn factor_solve<const N: usize>(
    a: impl Fn(usize, usize) -> f64,
    diagonal: impl Fn(usize) -> f64,
    y: &mut [f64; N],
) -> Result<(), (usize, f64)> {
    // u[j][i] = U[i][j]: column j of U, rows 0..=j.
    let mut u = [[0.0f64; N]; N];
    // Reciprocals of the diagonal: N divisions instead of N (N + 3) / 2.
    let mut inv = [0.0f64; N];
    for j in 0..N {
        for i in 0..j {
            let dot = dot_prefix(&u[i], &u[j], i);
            u[j][i] = (a(i, j) - dot) * inv[i];
        }
        let pivot = a(j, j) - dot_prefix(&u[j], &u[j], j);
        if pivot.is_nan() || pivot <= PIVOT_RTOL * diagonal(j).abs() {
            return Err((j, pivot));
        }
        u[j][j] = pivot.sqrt();
        inv[j] = 1.0 / u[j][j];
    }
    for i in 0..N {
        y[i] = (y[i] - dot_prefix(&u[i], y, i)) * inv[i];
    }
    for i in (0..N).rev() {
        y[i] *= inv[i];
        let yi = y[i];
        for (yk, uik) in y[..i].iter_mut().zip(&u[i][..i]) {
            *yk -= uik * yi;
        }
    }
    Ok(())
}

/// `Σ_{k < n} a_k b_k`.
#[inline(always)]
fn dot_prefix(a: &[f64], b: &[f64], n: usize) -> f64 {
    a[..n].iter().zip(&b[..n]).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A column-major N x N mass matrix `[[m 1, B], [Bᵀ, D]]`, positive
    /// definite: `D = Bᵀ B / m + G Gᵀ + 1` for pseudo-random B and G.
    fn free_root_matrix<const N: usize>(mass: f64, seed: u64) -> Vec<f64> {
        let mut unit = crate::math::test_sequence(seed);
        let mut next = || unit() - 0.5;
        let r = N - 3;
        let b: Vec<[f64; 3]> = (0..r).map(|_| [next(), next(), next()]).collect();
        let g: Vec<Vec<f64>> = (0..r).map(|_| (0..r).map(|_| next()).collect()).collect();
        let mut m = vec![0.0; N * N];
        for i in 0..3 {
            m[i * N + i] = mass;
        }
        for j in 0..r {
            for i in 0..3 {
                m[(3 + j) * N + i] = b[j][i];
                m[i * N + 3 + j] = b[j][i];
            }
            for i in 0..r {
                let btb: f64 = (0..3).map(|k| b[i][k] * b[j][k]).sum();
                let ggt: f64 = (0..r).map(|k| g[i][k] * g[j][k]).sum();
                m[(3 + j) * N + 3 + i] = btb / mass + ggt + if i == j { 1.0 } else { 0.0 };
            }
        }
        m
    }

    #[test]
    fn the_free_root_elimination_solves_the_same_system() {
        fn check<const N: usize, const R: usize>(seed: u64) {
            let m = free_root_matrix::<N>(2.5, seed);
            let b: Vec<f64> = (0..N).map(|i| (i as f64 + 0.5).sin()).collect();
            let (mut x, mut y) = (b.clone(), b.clone());
            solve_fixed_free_root::<N, R>(&m, &mut x).unwrap();
            solve_fixed::<N>(&m, &mut y).unwrap();
            for i in 0..N {
                // The residual of M x = b, and the same x as the full Cholesky.
                let mx: f64 = (0..N).map(|j| m[j * N + i] * x[j]).sum();
                assert!(
                    (mx - b[i]).abs() < 1e-13,
                    "N = {N}: residual {} at {i}",
                    mx - b[i]
                );
                assert!(
                    (x[i] - y[i]).abs() < 1e-12 * (1.0 + y[i].abs()),
                    "N = {N}: {x:?} vs {y:?}"
                );
            }
        }
        for seed in 0..20 {
            check::<6, 3>(seed);
            check::<7, 4>(seed);
            check::<9, 6>(seed);
            check::<12, 9>(seed);
        }
    }

    #[test]
    fn the_free_root_elimination_names_the_failing_pivot() {
        // A massless root: the first pivot.
        let mut m = free_root_matrix::<7>(2.5, 3);
        for i in 0..3 {
            m[i * 7 + i] = 0.0;
        }
        assert_eq!(
            solve_fixed_free_root::<7, 4>(&m, &mut [1.0; 7]),
            Err((0, 0.0))
        );
        // Speed 5 a combination of the others: D − Bᵀ B / m singular in its
        // third row and column, as the full Cholesky reports.
        let mut m = free_root_matrix::<7>(2.5, 4);
        for i in 0..7 {
            let v = m[3 * 7 + i] + m[4 * 7 + i];
            m[5 * 7 + i] = v;
            m[i * 7 + 5] = v;
        }
        m[5 * 7 + 5] = m[3 * 7 + 3] + 2.0 * m[4 * 7 + 3] + m[4 * 7 + 4];
        let full = solve_fixed::<7>(&m, &mut [1.0; 7]).unwrap_err();
        let free = solve_fixed_free_root::<7, 4>(&m, &mut [1.0; 7]).unwrap_err();
        assert_eq!((free.0, full.0), (5, 5));
        assert!(free.1.abs() < 1e-12 * m[5 * 7 + 5], "{free:?}");
        // A pivot measured against the diagonal entry of M it came from: a
        // speed whose diagonal is almost all the translations' coupling
        // (B column 3 of size 1e3, the Schur complement's pivot 1e-9, below
        // 1e-13 of M's diagonal 1e6 but above 1e-13 of every other entry).
        let mut m = vec![0.0; 49];
        for i in 0..3 {
            m[i * 7 + i] = 1.0;
        }
        let b = [
            [0.3, -0.2, 0.1],
            [0.1, 0.4, -0.3],
            [-0.2, 0.1, 0.5],
            [1e3, 0.0, 0.0],
        ];
        for j in 0..4 {
            for i in 0..3 {
                m[(3 + j) * 7 + i] = b[j][i];
                m[i * 7 + 3 + j] = b[j][i];
            }
            for i in 0..4 {
                let btb: f64 = (0..3).map(|k| b[i][k] * b[j][k]).sum();
                let g = if i != j {
                    0.0
                } else if j == 3 {
                    1e-9
                } else {
                    1.0
                };
                m[(3 + j) * 7 + 3 + i] = btb + g;
            }
        }
        assert_eq!(solve_fixed::<7>(&m, &mut [1.0; 7]).unwrap_err().0, 6);
        assert_eq!(
            solve_fixed_free_root::<7, 4>(&m, &mut [1.0; 7])
                .unwrap_err()
                .0,
            6
        );
        // A small positive mass is a valid pivot.
        let m = free_root_matrix::<7>(1e-8, 6);
        let mut x = [1.0; 7];
        solve_fixed_free_root::<7, 4>(&m, &mut x).unwrap();
        assert!(x.iter().all(|v| v.is_finite()));
        // NaN anywhere in the rotation block.
        let mut m = free_root_matrix::<7>(2.5, 5);
        m[6 * 7 + 6] = f64::NAN;
        assert_eq!(
            solve_fixed_free_root::<7, 4>(&m, &mut [1.0; 7])
                .unwrap_err()
                .0,
            6
        );
    }
}
