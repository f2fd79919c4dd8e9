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

/// The tree of speeds: the parent array `λ` and, for each speed `r`, the
/// first speed `run_start[r]` of the run `run_start[r] ..= r` of consecutive
/// ancestors ending at `r` (`λ(i) = i − 1` inside a run). A speed's
/// ancestors are a few such runs (one per joint chain it hangs from), so
/// the inner loops below run over contiguous column slices and vectorize.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpeedTree {
    pub lambda: Vec<Option<usize>>,
    pub run_start: Vec<usize>,
}

impl SpeedTree {
    /// The tree of the parent array `lambda` (`λ(i) < i`).
    pub fn new(lambda: Vec<Option<usize>>) -> SpeedTree {
        let mut run_start = Vec::with_capacity(lambda.len());
        for (r, p) in lambda.iter().enumerate() {
            let s = match *p {
                Some(p) if p + 1 == r => run_start[p],
                _ => r,
            };
            run_start.push(s);
        }
        SpeedTree { lambda, run_start }
    }

    /// Calls `f` with each run of `x` and its ancestors, from `x` up.
    #[inline(always)]
    fn for_runs(&self, x: usize, mut f: impl FnMut(std::ops::RangeInclusive<usize>)) {
        let mut x = Some(x);
        while let Some(e) = x {
            let s = self.run_start[e];
            f(s..=e);
            x = self.lambda[s];
        }
    }
}

/// Factors the upper triangle of the column-major `n x n` matrix `a` (entry
/// `(i, j)`, `i <= j`, at `a[j n + i]`) into `m`, same layout: on return the
/// strict upper triangle of `m` holds `Lᵀ` (`L_ji` at `(i, j)`) and its
/// diagonal holds `D`. Only entries on the sparsity pattern of `tree` are
/// read or written.
///
/// A pivot that is NaN or not above `rtol` times the diagonal entry of `a` it
/// came from is returned as `Err((index, pivot))`: the speed is numerically
/// dependent on the others.
pub(crate) fn factor(
    a: &[f64],
    m: &mut [f64],
    n: usize,
    tree: &SpeedTree,
    rtol: f64,
) -> Result<(), (usize, f64)> {
    debug_assert!(a.len() == n * n && m.len() == n * n && tree.lambda.len() == n);
    for k in 0..n {
        tree.for_runs(k, |run| {
            let col = k * n;
            m[col + run.start()..=col + run.end()]
                .copy_from_slice(&a[col + run.start()..=col + run.end()]);
        });
    }
    for k in (0..n).rev() {
        let d = m[k * n + k];
        if d.is_nan() || d <= rtol * a[k * n + k].abs() {
            return Err((k, d));
        }
        let d_inv = 1.0 / d;
        // Column k holds M_ik for the ancestors i of k: eliminate k from
        // every pair (j, i) of its ancestors, j <= i, i.e. column i minus
        // (M_ik / d) times column k over i's ancestors.
        let (head, col_k) = m.split_at_mut(k * n);
        let col_k = &mut col_k[..k];
        let mut i = tree.lambda[k];
        while let Some(ii) = i {
            let a = col_k[ii] * d_inv;
            let col_i = &mut head[ii * n..ii * n + ii + 1];
            tree.for_runs(ii, |run| {
                for (x, y) in col_i[run.clone()].iter_mut().zip(&col_k[run]) {
                    *x -= a * y;
                }
            });
            col_k[ii] = a;
            i = tree.lambda[ii];
        }
    }
    Ok(())
}

/// Solves `Lᵀ D L x = b` in place (`x` holds `b` on entry) with the factor
/// written by [`factor`].
pub(crate) fn solve_in_place(m: &[f64], n: usize, tree: &SpeedTree, x: &mut [f64]) {
    // Lᵀ y = b, from the leaves up: y_i = b_i − Σ_{k: i ancestor of k} L_ki y_k.
    for k in (0..n).rev() {
        let (xs, xk) = x.split_at_mut(k);
        let xk = xk[0];
        let col = &m[k * n..k * n + k];
        if let Some(p) = tree.lambda[k] {
            tree.for_runs(p, |run| {
                for (xi, l) in xs[run.clone()].iter_mut().zip(&col[run]) {
                    *xi -= l * xk;
                }
            });
        }
    }
    // D z = y, then L x = z from the root down.
    for k in 0..n {
        let mut s = 0.0;
        if let Some(p) = tree.lambda[k] {
            let col = &m[k * n..k * n + k];
            tree.for_runs(p, |run| {
                s += col[run.clone()]
                    .iter()
                    .zip(&x[run])
                    .map(|(l, xi)| l * xi)
                    .sum::<f64>();
            });
        }
        x[k] = x[k] / m[k * n + k] - s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random symmetric positive definite matrix with the sparsity of the
    /// tree `lambda`: `M = Σ_leaf-paths` of rank-one terms plus a diagonal.
    fn tree_matrix(lambda: &[Option<usize>], seed: u64) -> Vec<f64> {
        let n = lambda.len();
        let mut unit = crate::math::test_sequence(seed);
        let mut next = || unit() - 0.5;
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
        let tree = SpeedTree::new(lambda.to_vec());
        let mut f = vec![f64::NAN; n * n];
        factor(&m, &mut f, n, &tree, 1e-13).unwrap();
        let mut x = b.clone();
        solve_in_place(&f, n, &tree, &mut x);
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
        let tree = SpeedTree::new(lambda.to_vec());
        let err = factor(&m, &mut [0.0; 4], 2, &tree, 1e-13).unwrap_err();
        assert_eq!(err.0, 0);
        assert!(err.1.abs() < 1e-15);
    }
}
