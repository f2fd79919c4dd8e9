//! Small dense kernels on row-major `s x s` slices, for the constraint
//! equations (constrained mass matrices, Gram matrices `A Aᵀ`, Newton
//! Jacobians), with one pivot rule per kind of kernel:
//!
//! - Cholesky ([`cholesky_in_place`], the same rule as the column-major
//!   kernels of the mass matrix in [`super::cholesky`], [`super::cholesky_fixed`]
//!   and [`super::ltdl`]): a pivot that is NaN or not above `rtol` times the
//!   diagonal entry it came from is round-off, and the row is numerically
//!   dependent on the ones before it. The caller chooses `rtol` for what
//!   the matrix is: [`super::PIVOT_RTOL`] for a mass matrix, the square of
//!   the rank tolerance for a Gram matrix `A Aᵀ` (whose pivots are squares
//!   of the rows' independent parts).
//! - LU with partial pivoting ([`lu_solve`]): a pivot whose magnitude is NaN
//!   or not above `rtol` times the largest entry of the matrix.

/// Cholesky `a = L Lᵀ` of the symmetric row-major `s x s` matrix `a` in place
/// (the lower triangle becomes `L`; the strict upper triangle is not read).
///
/// A failing pivot (see the [module docs](self)) is returned as
/// `Err((index, pivot))`, the diagonal entry `a[index][index]` left as it
/// was on entry.
pub(crate) fn cholesky_in_place(a: &mut [f64], s: usize, rtol: f64) -> Result<(), (usize, f64)> {
    debug_assert!(a.len() >= s * s);
    for j in 0..s {
        let diag = a[j * s + j];
        for i in j..s {
            let mut v = a[i * s + j];
            for k in 0..j {
                v -= a[i * s + k] * a[j * s + k];
            }
            if i == j {
                if v.is_nan() || v <= rtol * diag.abs() {
                    return Err((j, v));
                }
                a[j * s + j] = v.sqrt();
            } else {
                a[i * s + j] = v / a[j * s + j];
            }
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place (`x` holds `b` on entry) with the factor of
/// [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &[f64], s: usize, x: &mut [f64]) {
    for i in 0..s {
        let mut v = x[i];
        for k in 0..i {
            v -= l[i * s + k] * x[k];
        }
        x[i] = v / l[i * s + i];
    }
    for i in (0..s).rev() {
        let mut v = x[i];
        for k in i + 1..s {
            v -= l[k * s + i] * x[k];
        }
        x[i] = v / l[i * s + i];
    }
}

/// Solves the row-major `s x s` system `a x = b` in place (`b` becomes `x`,
/// `a` its LU factors) by Gaussian elimination with partial pivoting. A
/// failing pivot (see the [module docs](self)) gives `Err((index, pivot /
/// max |a|))`.
pub(crate) fn lu_solve(
    a: &mut [f64],
    b: &mut [f64],
    s: usize,
    rtol: f64,
) -> Result<(), (usize, f64)> {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..s {
        let p = (k..s)
            .max_by(|&i, &j| a[i * s + k].abs().total_cmp(&a[j * s + k].abs()))
            .unwrap_or(k);
        let pivot = a[p * s + k];
        if pivot.is_nan() || pivot.abs() <= rtol * scale {
            return Err((k, if scale > 0.0 { pivot / scale } else { pivot }));
        }
        if p != k {
            for j in 0..s {
                a.swap(k * s + j, p * s + j);
            }
            b.swap(k, p);
        }
        for i in k + 1..s {
            let f = a[i * s + k] / pivot;
            for j in k..s {
                a[i * s + j] -= f * a[k * s + j];
            }
            b[i] -= f * b[k];
        }
    }
    for k in (0..s).rev() {
        let mut v = b[k];
        for j in k + 1..s {
            v -= a[k * s + j] * b[j];
        }
        b[k] = v / a[k * s + k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_and_lu_solve_a_small_system() {
        // a = [[4, 2, 0], [2, 5, 1], [0, 1, 3]], b = a (1, -1, 2).
        let a = [4.0, 2.0, 0.0, 2.0, 5.0, 1.0, 0.0, 1.0, 3.0];
        let b = [2.0, -1.0, 5.0];
        let mut l = a;
        cholesky_in_place(&mut l, 3, 1e-13).unwrap();
        let mut x = b;
        cholesky_solve(&l, 3, &mut x);
        let mut lu = a;
        let mut y = b;
        lu_solve(&mut lu, &mut y, 3, 1e-10).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((xi - yi).abs() < 1e-15);
        }
        assert!(
            (x[0] - 1.0).abs() < 1e-15 && (x[1] + 1.0).abs() < 1e-15 && (x[2] - 2.0).abs() < 1e-15
        );
    }

    #[test]
    fn a_dependent_row_is_refused_by_both() {
        let a = [1.0, 2.0, 2.0, 4.0];
        let mut l = a;
        assert_eq!(cholesky_in_place(&mut l, 2, 1e-13).map_err(|e| e.0), Err(1));
        let (mut lu, mut b) = (a, [1.0, 2.0]);
        assert_eq!(lu_solve(&mut lu, &mut b, 2, 1e-10).map_err(|e| e.0), Err(1));
    }
}
