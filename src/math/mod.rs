//! Crate-private numerics: spatial (6D) algebra and the dense Cholesky
//! kernels. Nothing here knows about bodies or joints; the passes in
//! [`crate::algorithms`] call it. A tree-sparse LTDL factorization (the
//! mass matrix's branch-induced sparsity) belongs here too, one file of its
//! own.

pub(crate) mod articulated_inertia;
pub(crate) mod cholesky;
pub(crate) mod cholesky_fixed;
pub(crate) mod dense;
pub(crate) mod ltdl;
pub(crate) mod spatial;

/// Relative pivot threshold of the Cholesky factorizations: below ~450 ulps
/// (1e-13) of the diagonal entry it came from, the pivot is round-off (the speed is
/// numerically dependent on earlier ones) and du/dt would be noise.
pub(crate) const PIVOT_RTOL: f64 = 1e-13;
