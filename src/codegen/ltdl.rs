//! The solve of Kane's equations `M du/dt = F − C` in the generator: the
//! tree-sparse `LᵀDL` factorization (Featherstone 2005) from the leaves up,
//! on any [`Real`] (the tracing scalar records it unrolled: only the
//! entries on the tree's sparsity pattern exist), and the free root's
//! variant that eliminates its translations first.

use super::real::Real;

/// [`solve_tree_ltdl`] with the free root's translations (speeds 0..3)
/// eliminated before its rotations (3..6), for a free root with no speeds
/// below it: its translational block of M is then `m 1` with `m` the
/// constant total mass, so those three pivots are constants and the
/// factorization's chain of divisions is three long instead of six (the
/// time-only part of du/dt, where the prescribed motions fix all of M, is
/// latency-bound). The pivots are returned by speed, as the solve's are.
pub(crate) fn solve_translations_first<T: Real>(
    speed_parent: &[Option<usize>],
    m: &[Vec<T>],
    rhs: &[T],
) -> (Vec<T>, Vec<(T, T)>) {
    let nu = rhs.len();
    // Position a of the permuted system holds speed perm(a); within the
    // root's six speeds (a chain, each the parent of the next) any order
    // keeps the tree's pattern.
    let perm = |a: usize| match a {
        0..3 => a + 3,
        3..6 => a - 3,
        _ => a,
    };
    let entry = |r: usize, s: usize| if r >= s { m[r][s] } else { m[s][r] };
    let mp: Vec<Vec<T>> = (0..nu)
        .map(|a| (0..=a).map(|b| entry(perm(a), perm(b))).collect())
        .collect();
    let bp: Vec<T> = (0..nu).map(|a| rhs[perm(a)]).collect();
    let (x, piv) = solve_tree_ltdl(speed_parent, mp, bp);
    let (mut udot, mut pivots) = (x.clone(), piv.clone());
    for a in 0..nu {
        udot[perm(a)] = x[a];
        pivots[perm(a)] = piv[a];
    }
    (udot, pivots)
}

/// `M x = b` by the tree-sparse `LᵀDL` factorization (Featherstone 2005)
/// from the leaves up, `m` in the storage of `kernel::Outputs::mass_matrix`
/// (`L`'s entries replace `M`'s); `speed_parent` the speed tree. Returns
/// `x` and each pivot `d_k` with the diagonal entry `M_kk` it came from.
pub(crate) fn solve_tree_ltdl<T: Real>(
    speed_parent: &[Option<usize>],
    mut m: Vec<Vec<T>>,
    rhs: Vec<T>,
) -> (Vec<T>, Vec<(T, T)>) {
    let nu = rhs.len();
    let zero = T::c(0.0);
    // Each pivot with the diagonal entry of M it came from.
    let mut pivots: Vec<(T, T)> = (0..nu).map(|k| (zero, m[k][k])).collect();
    let mut inv_d = vec![zero; nu];
    for k in (0..nu).rev() {
        let d = m[k][k];
        pivots[k].0 = d;
        inv_d[k] = T::c(1.0) / d;
        let mut i = speed_parent[k];
        while let Some(ii) = i {
            let a = m[k][ii] * inv_d[k];
            let mut jj = Some(ii);
            while let Some(j) = jj {
                m[ii][j] = m[ii][j] - a * m[k][j];
                jj = speed_parent[j];
            }
            m[k][ii] = a;
            i = speed_parent[ii];
        }
    }
    let mut y = rhs;
    for k in (0..nu).rev() {
        let mut i = speed_parent[k];
        while let Some(ii) = i {
            y[ii] = y[ii] - m[k][ii] * y[k];
            i = speed_parent[ii];
        }
    }
    for k in 0..nu {
        y[k] = y[k] * inv_d[k];
    }
    for k in 0..nu {
        let mut i = speed_parent[k];
        while let Some(ii) = i {
            y[k] = y[k] - m[k][ii] * y[ii];
            i = speed_parent[ii];
        }
    }
    (y, pivots)
}

#[cfg(test)]
mod tests {
    use super::{solve_translations_first, solve_tree_ltdl};
    use nalgebra::{DMatrix, DVector};

    /// The tree-sparse LᵀDL solve against a dense Cholesky on a branched
    /// tree (speeds 2 and 3 are siblings under 1; 4 hangs from 0), with a
    /// symmetric positive definite M that has the tree's pattern: its
    /// solution and its pivots (their product is det M), with M read only
    /// on and below the diagonal and only on the tree's pattern.
    #[test]
    fn tree_ltdl_solves_a_branched_tree() {
        let parent = [None, Some(0), Some(1), Some(1), Some(0)];
        let ancestor = |i: usize, j: usize| {
            let mut k = Some(i);
            while let Some(kk) = k {
                if kk == j {
                    return true;
                }
                k = parent[kk];
            }
            false
        };
        let n = parent.len();
        let entry = |i: usize, j: usize| {
            if i == j {
                6.0 + i as f64
            } else if ancestor(i, j) || ancestor(j, i) {
                1.0 + 0.25 * (i + j) as f64
            } else {
                0.0
            }
        };
        let m: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| entry(i, j)).collect())
            .collect();
        let rhs = vec![1.0, -2.0, 0.5, 3.0, -1.5];
        let dense = DMatrix::from_fn(n, n, |i, j| m[i][j]);
        let exact = dense
            .clone()
            .cholesky()
            .unwrap()
            .solve(&DVector::from_vec(rhs.clone()));
        // Poison what a tree-sparse solve must not read: the upper
        // triangle and the entries off the tree's pattern (a dense
        // factorization would read them).
        let mut lower = m.clone();
        for (i, row) in lower.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                if j > i || !ancestor(i, j) {
                    *x = f64::NAN;
                }
            }
        }
        let (x, pivots) = solve_tree_ltdl(&parent, lower, rhs);
        for i in 0..n {
            assert!((x[i] - exact[i]).abs() <= 1e-14, "{x:?} {exact}");
        }
        let det: f64 = pivots.iter().map(|p| p.0).product();
        assert!(
            (det / dense.determinant() - 1.0).abs() <= 1e-13,
            "{pivots:?}"
        );
        // The leaves' pivots are their diagonal entries, the root's is not.
        assert_eq!(pivots[2].0, m[2][2]);
        assert_eq!(pivots[4].0, m[4][4]);
        assert!(pivots[0].0 < m[0][0]);
    }

    /// The free root's variant: a free root's six speeds (a chain, the
    /// translational block `m 1`) beside a second tree of two speeds. The
    /// solution is the dense solve's, the translations' pivots are the mass
    /// itself (eliminated first, before any update), and the pivots come
    /// back by speed, each with its own diagonal entry.
    #[test]
    fn translations_first_solves_and_returns_pivots_by_speed() {
        let parent = [
            None,
            Some(0),
            Some(1),
            Some(2),
            Some(3),
            Some(4),
            None,
            Some(6),
        ];
        let n = parent.len();
        let mass = 7.0;
        // Coupling h (the first moment) between translations and rotations.
        let h = [0.3, -0.2, 0.5];
        let entry = |i: usize, j: usize| -> f64 {
            let (r, s) = (i.max(j), i.min(j));
            match (r, s) {
                _ if r == s && r < 3 => mass,
                (0..3, _) => 0.0,
                (3..6, 0..3) => h[(r + s) % 3] * if r - 3 == s { 0.0 } else { 1.0 },
                (3..6, 3..6) if r == s => 2.0 + r as f64,
                (3..6, _) => 0.1 * (r + s) as f64,
                (6, 6) => 3.0,
                (7, 7) => 1.5,
                (7, 6) => 0.4,
                _ => 0.0,
            }
        };
        let m: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..=i).map(|j| entry(i, j)).collect())
            .collect();
        let rhs = vec![1.0, -2.0, 0.5, 3.0, -1.5, 0.25, 2.0, -0.75];
        let dense = DMatrix::from_fn(n, n, entry);
        let exact = dense
            .clone()
            .cholesky()
            .unwrap()
            .solve(&DVector::from_vec(rhs.clone()));
        let (x, pivots) = solve_translations_first(&parent, &m, &rhs);
        for i in 0..n {
            assert!((x[i] - exact[i]).abs() <= 1e-14, "{x:?} {exact}");
            assert_eq!(pivots[i].1, entry(i, i), "{pivots:?}");
        }
        for p in &pivots[..3] {
            assert_eq!(p.0, mass, "{pivots:?}");
        }
        // The last-eliminated rotation carries the Schur complement.
        assert!(pivots[3].0 < entry(3, 3), "{pivots:?}");
        let det: f64 = pivots.iter().map(|p| p.0).product();
        assert!(
            (det / dense.determinant() - 1.0).abs() <= 1e-13,
            "{pivots:?}"
        );
    }
}
