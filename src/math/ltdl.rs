//! Tree-sparse `LᵀDL` factorization of a mass matrix (Featherstone, *Rigid
//! Body Dynamics Algorithms*, 2008, §6.5; the factorization Pinocchio's
//! `cholesky::decompose` uses).
//!
//! With the speeds numbered parents first and `λ(i) < i` the parent of speed
//! `i` (the previous speed of the same joint, or the last speed of the nearest
//! ancestor joint that has speeds), `M_ij` is structurally zero unless one of
//! `i`, `j` is an ancestor of the other. Factoring `M = Lᵀ D L` from the
//! leaves up (L unit lower triangular) produces no fill-in outside that
//! pattern, so the work is O(Σ_i d_i²) for speed depths `d_i` (O(n d²) for a
//! tree of depth d) instead of O(n³/6), and branches never touch each other.

/// Factors the upper triangle of the column-major `n x n` matrix `a` (entry
/// `(i, j)`, `i <= j`, at `a[j n + i]`) into `m`, same layout: on return the
/// strict upper triangle of `m` holds `Lᵀ` (`L_ji` at `(i, j)`) and its
/// diagonal holds `D`. Only entries on the sparsity pattern of `lambda` are
/// read or written.
///
/// A pivot that is NaN or not above `rtol` times the diagonal entry of `a` it
/// came from is returned as `Err((index, pivot))`: the speed is numerically
/// dependent on the others.
pub(crate) fn factor(
    a: &[f64],
    m: &mut [f64],
    n: usize,
    lambda: &[Option<usize>],
    rtol: f64,
) -> Result<(), (usize, f64)> {
    debug_assert!(a.len() == n * n && m.len() == n * n && lambda.len() == n);
    for k in 0..n {
        m[k * n + k] = a[k * n + k];
        let mut i = lambda[k];
        while let Some(ii) = i {
            m[k * n + ii] = a[k * n + ii];
            i = lambda[ii];
        }
    }
    for k in (0..n).rev() {
        let d = m[k * n + k];
        if d.is_nan() || d <= rtol * a[k * n + k].abs() {
            return Err((k, d));
        }
        let d_inv = 1.0 / d;
        // Column k holds M_ik for the ancestors i of k: eliminate k from
        // every pair (i, j) of its ancestors, j <= i.
        let mut i = lambda[k];
        while let Some(ii) = i {
            let a = m[k * n + ii] * d_inv;
            let mut j = Some(ii);
            while let Some(jj) = j {
                m[ii * n + jj] -= a * m[k * n + jj];
                j = lambda[jj];
            }
            m[k * n + ii] = a;
            i = lambda[ii];
        }
    }
    Ok(())
}

/// Solves `Lᵀ D L x = b` in place (`x` holds `b` on entry) with the factor
/// written by [`factor`].
pub(crate) fn solve_in_place(m: &[f64], n: usize, lambda: &[Option<usize>], x: &mut [f64]) {
    // Lᵀ y = b, from the leaves up: y_i = b_i − Σ_{k: i ancestor of k} L_ki y_k.
    for k in (0..n).rev() {
        let xk = x[k];
        let mut i = lambda[k];
        while let Some(ii) = i {
            x[ii] -= m[k * n + ii] * xk;
            i = lambda[ii];
        }
    }
    // D z = y, then L x = z from the root down.
    for k in 0..n {
        x[k] /= m[k * n + k];
        let mut s = 0.0;
        let mut i = lambda[k];
        while let Some(ii) = i {
            s += m[k * n + ii] * x[ii];
            i = lambda[ii];
        }
        x[k] -= s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random symmetric positive definite matrix with the sparsity of the
    /// tree `lambda`: `M = Σ_leaf-paths` of rank-one terms plus a diagonal.
    fn tree_matrix(lambda: &[Option<usize>], seed: u64) -> Vec<f64> {
        let n = lambda.len();
        let mut rng = seed;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut m = vec![0.0; n * n];
        // For each speed k, a random vector on its ancestor path: its outer
        // product keeps the tree pattern (like a body's inertia seen by the
        // speeds that move it).
        for k in 0..n {
            let mut path = vec![k];
            let mut a = lambda[k];
            while let Some(i) = a {
                path.push(i);
                a = lambda[i];
            }
            let v: Vec<f64> = path.iter().map(|_| next()).collect();
            for (pi, &i) in path.iter().enumerate() {
                for (pj, &j) in path.iter().enumerate() {
                    m[j * n + i] += v[pi] * v[pj];
                }
            }
            m[k * n + k] += 0.5;
        }
        m
    }

    #[test]
    fn solves_like_a_dense_cholesky_on_a_branched_tree() {
        // Two branches of three speeds on a root of two speeds.
        let lambda = [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(1),
            Some(5),
            Some(6),
        ];
        let n = lambda.len();
        let m = tree_matrix(&lambda, 7);
        // Entries across branches are zero by construction.
        assert_eq!(m[5 * n + 3], 0.0);
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let dense = nalgebra::DMatrix::from_column_slice(n, n, &m);
        let expected = dense
            .clone()
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_column_slice(&b));
        let mut f = vec![f64::NAN; n * n];
        factor(&m, &mut f, n, &lambda, 1e-13).unwrap();
        let mut x = b.clone();
        solve_in_place(&f, n, &lambda, &mut x);
        for i in 0..n {
            assert!(
                (x[i] - expected[i]).abs() < 1e-12 * expected.amax(),
                "{i}: {} {}",
                x[i],
                expected[i]
            );
        }
        // The residual of the original system, independent of nalgebra.
        for i in 0..n {
            let r: f64 = (0..n).map(|j| dense[(i, j)] * x[j]).sum::<f64>() - b[i];
            assert!(r.abs() < 1e-12, "row {i}: residual {r}");
        }
    }

    #[test]
    fn reports_a_dependent_speed() {
        // [[1, 1], [1, 1]]: the second speed duplicates the first.
        let lambda = [None, Some(0)];
        let m = vec![1.0, 1.0, 1.0, 1.0];
        let err = factor(&m, &mut [0.0; 4], 2, &lambda, 1e-13).unwrap_err();
        assert_eq!(err.0, 0);
        assert!(err.1.abs() < 1e-15);
    }
}
