//! The tree's tables, built once by [`ModelBuilder::build`](super::ModelBuilder::build):
//! the parent array, a depth-first order with every subtree a contiguous
//! range of it, and the prescribed joints. They make "does body `a` support
//! body `b`" an O(1) query and every subtree a slice, which the passes (and
//! the sparse factorizations and articulated-body path to come) walk instead
//! of searching the tree.
//!
//! Body indices themselves are a topological order (parents before
//! children, see [`crate::model`]): a forward sweep `0..n` visits every
//! parent before its children, a reverse sweep every child before its parent.
//! The depth-first order is a second topological order in which, in
//! addition, each subtree is contiguous.

use std::ops::Range;

/// Parent array, depth-first order and subtree ranges of a body tree (a
/// forest: several bodies may hang from the ground).
#[derive(Debug, Clone, Default)]
pub(crate) struct Topology {
    /// Parent of each body, `None` for a joint to the ground; every parent
    /// index is smaller than its child's. The same links as `JointData::parent`:
    /// the du/dt sweeps follow that copy, as the joint record is loaded there
    /// anyway (indexing this array cost the space robot's du/dt 2.8 % more
    /// instructions, measured with callgrind).
    pub parent: Vec<Option<usize>>,
    /// The bodies in depth-first preorder: roots in index order, each
    /// followed by its subtree, children in index order.
    pub dfs_order: Vec<usize>,
    /// Position of each body in [`dfs_order`](Self::dfs_order).
    pub dfs_index: Vec<usize>,
    /// One past the last position of each body's subtree in
    /// [`dfs_order`](Self::dfs_order): body `k`'s subtree is
    /// `dfs_order[dfs_index[k]..subtree_end[k]]`.
    pub subtree_end: Vec<usize>,
    /// The bodies whose joints are prescribed, in index order.
    pub prescribed: Vec<usize>,
}

impl Topology {
    /// The tables of the tree with parent array `parent` (every parent index
    /// smaller than its child's); `prescribed[k]` tells whether body `k`'s
    /// joint is prescribed. O(n).
    pub fn new(parent: Vec<Option<usize>>, prescribed: impl Iterator<Item = bool>) -> Topology {
        let n = parent.len();
        debug_assert!(
            parent
                .iter()
                .enumerate()
                .all(|(k, p)| p.is_none_or(|p| p < k))
        );
        // Children lists in compressed form: the children of body p are
        // `child[first_child[p]..first_child[p + 1]]`, in index order.
        let mut first_child = vec![0usize; n + 1];
        for &p in parent.iter().flatten() {
            first_child[p + 1] += 1;
        }
        for p in 0..n {
            first_child[p + 1] += first_child[p];
        }
        let mut next = first_child.clone();
        let mut child = vec![0usize; n];
        for (k, &p) in parent.iter().enumerate() {
            if let Some(p) = p {
                child[next[p]] = k;
                next[p] += 1;
            }
        }
        // Iterative preorder (a recursion would overflow the stack on a long
        // chain). Children are pushed in reverse so they pop in index order.
        let mut dfs_order = Vec::with_capacity(n);
        let mut stack = Vec::new();
        for root in (0..n).filter(|&k| parent[k].is_none()) {
            stack.push(root);
            while let Some(k) = stack.pop() {
                dfs_order.push(k);
                stack.extend(child[first_child[k]..first_child[k + 1]].iter().rev());
            }
        }
        let mut dfs_index = vec![0usize; n];
        for (i, &k) in dfs_order.iter().enumerate() {
            dfs_index[k] = i;
        }
        // A subtree ends where its last descendant does: children have larger
        // indices, so one reverse sweep sees every child before its parent.
        let mut subtree_end: Vec<usize> = dfs_index.iter().map(|&i| i + 1).collect();
        for k in (0..n).rev() {
            if let Some(p) = parent[k] {
                subtree_end[p] = subtree_end[p].max(subtree_end[k]);
            }
        }
        let prescribed = prescribed
            .enumerate()
            .filter_map(|(k, is)| is.then_some(k))
            .collect();
        Topology {
            parent,
            dfs_order,
            dfs_index,
            subtree_end,
            prescribed,
        }
    }

    /// True if body `ancestor` is `body` or on its path to the ground. O(1).
    #[inline]
    pub fn supports(&self, ancestor: usize, body: usize) -> bool {
        let i = self.dfs_index[body];
        self.dfs_index[ancestor] <= i && i < self.subtree_end[ancestor]
    }

    /// Positions of body `k`'s subtree in [`dfs_order`](Self::dfs_order).
    pub fn subtree_range(&self, k: usize) -> Range<usize> {
        self.dfs_index[k]..self.subtree_end[k]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `supports` by walking to the root: the definition the table must match.
    fn supports_by_walk(parent: &[Option<usize>], ancestor: usize, body: usize) -> bool {
        let mut k = Some(body);
        while let Some(i) = k {
            if i == ancestor {
                return true;
            }
            k = parent[i];
        }
        false
    }

    fn forest(n: usize, seed: u64) -> Vec<Option<usize>> {
        let mut s = seed;
        (0..n)
            .map(|k| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                // About one body in eight hangs from the ground.
                let r = (s >> 33) as usize;
                (k > 0 && !r.is_multiple_of(8)).then(|| r % k)
            })
            .collect()
    }

    #[test]
    fn supports_and_subtrees_match_the_walk_to_the_root() {
        for seed in 0..20 {
            let parent = forest(40, seed);
            let t = Topology::new(parent.clone(), (0..40).map(|k| k % 3 == 0));
            let mut seen = t.dfs_order.clone();
            seen.sort_unstable();
            assert_eq!(seen, (0..40).collect::<Vec<_>>(), "a permutation");
            for a in 0..40 {
                let mut subtree: Vec<usize> = t.dfs_order[t.subtree_range(a)].to_vec();
                subtree.sort_unstable();
                let expected: Vec<usize> = (0..40)
                    .filter(|&b| supports_by_walk(&parent, a, b))
                    .collect();
                assert_eq!(subtree, expected, "subtree of {a}, seed {seed}");
                for b in 0..40 {
                    assert_eq!(t.supports(a, b), supports_by_walk(&parent, a, b));
                }
            }
            assert_eq!(
                t.prescribed,
                (0..40).filter(|k| k % 3 == 0).collect::<Vec<_>>()
            );
        }
    }

    #[test]
    fn a_long_chain_needs_no_recursion() {
        let n: usize = 200_000;
        let parent: Vec<Option<usize>> = (0..n).map(|k| k.checked_sub(1)).collect();
        let t = Topology::new(parent, std::iter::repeat_n(false, n));
        assert_eq!(t.dfs_order, (0..n).collect::<Vec<_>>());
        assert_eq!(t.subtree_range(0), 0..n);
        assert_eq!(t.subtree_range(n - 1), n - 1..n);
        assert!(t.supports(3, n - 1) && !t.supports(n - 1, 3));
    }
}
