//! The choice between the two ways of solving for du/dt.
//!
//! - [`ForwardDynamics::MassMatrix`]: Kane's equations as `M du/dt = F − C`,
//!   the mass matrix by composite inertias (O(n d) for n bodies at depth d)
//!   and a Cholesky factorization (a fixed-size kernel up to 12 speeds, the
//!   tree-sparse `LᵀDL` above, O(n d²)). Memory O(nu²).
//! - [`ForwardDynamics::ArticulatedBody`]: the articulated-body recursion,
//!   O(n) in time and memory, no mass matrix formed.
//!
//! Both give the same du/dt to round-off. [`ForwardDynamics::Auto`] (the
//! default) picks the mass matrix up to [`AUTO_MASS_MATRIX_MAX_NU`] = 8
//! speeds, or [`AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT`] = 10 when body 0 is on a
//! free joint to the ground (whose rows of the mass-matrix path are formed
//! in closed form), and the articulated body above. The crossover, measured on the
//! free-floating chains and trees of
//! [`floating_tree`](crate::models::floating_tree::floating_tree) (a free
//! base with 1 to 4 links): callgrind instructions per du/dt, mass matrix /
//! articulated body, 6.17 k / 6.26 k at 7 speeds, 8.17 k / 7.90 k at 8,
//! 10.2 k / 9.5 k at 9, 12.6 k / 11.1 k at 10; in interleaved timings the
//! mass matrix is still as fast or faster at 8 and 9 speeds (0.80–0.90 µs
//! against 0.84–1.25 µs at 8: its Cholesky keeps more independent work in
//! flight than the recursion's chain of dependent steps), so the crossover
//! stays at 8. At 14 speeds the articulated body takes 0.63 of the time, at
//! 22 about half (see `benches/README.md`). Those counts predate the free
//! root's closed form on the mass-matrix path (`algorithms::free_root`);
//! with it, on the same models: 4.33 k / 6.22 k at 7 speeds, 6.08 k /
//! 7.81 k at 8, 10.6 k / 11.0 k at 10 (measured before the pre-sliced
//! equations pass, 3 % fewer at 7), and in alternating timings of both
//! paths forced at 10 speeds (free base + 4 links) the mass matrix took
//! 1.07–1.14 µs against 1.11–1.21 µs: with a free root the crossover is
//! at 10 speeds.

/// How [`Model::udot`](crate::Model::udot) solves for du/dt. Set it with
/// [`Model::with_forward_dynamics`](crate::Model::with_forward_dynamics)
/// (on any model: built, imported, built-in).
///
/// The mass matrix, the generalized forces and the partial velocity tables
/// stay available whatever the choice, through
/// [`Model::dynamics`](crate::Model::dynamics),
/// [`Model::mass_matrix`](crate::Model::mass_matrix) and
/// [`Model::kinematics`](crate::Model::kinematics).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum ForwardDynamics {
    /// The faster of the two for the model's size (the default): the mass
    /// matrix up to [`AUTO_MASS_MATRIX_MAX_NU`] speeds (up to
    /// [`AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT`] on a free-floating base), the
    /// articulated body above.
    #[default]
    Auto,
    /// The mass matrix and its Cholesky factorization.
    MassMatrix,
    /// The articulated-body recursion (Featherstone), O(n).
    #[doc(alias = "aba")]
    ArticulatedBody,
}

/// The largest number of generalized speeds for which
/// [`ForwardDynamics::Auto`] uses the mass matrix.
pub const AUTO_MASS_MATRIX_MAX_NU: usize = 8;

/// The largest number of generalized speeds for which
/// [`ForwardDynamics::Auto`] uses the mass matrix on a model whose body 0 is
/// on a free joint to the ground (a free-floating base).
pub const AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT: usize = 10;

impl ForwardDynamics {
    /// The method that runs for a model with `nu` speeds and no free-floating
    /// base: `self`, or for `Auto` the choice by size. Never returns `Auto`.
    pub fn resolve(self, nu: usize) -> ForwardDynamics {
        self.resolve_for(nu, false)
    }

    /// The method that runs for a model with `nu` speeds, whose body 0 is on
    /// a free joint to the ground when `free_root`: `self`, or for `Auto`
    /// the choice by size. Never returns `Auto`.
    ///
    /// ```
    /// use kane::ForwardDynamics;
    /// // A free base with four hinges: 10 speeds.
    /// assert_eq!(ForwardDynamics::Auto.resolve_for(10, true), ForwardDynamics::MassMatrix);
    /// assert_eq!(ForwardDynamics::Auto.resolve_for(10, false), ForwardDynamics::ArticulatedBody);
    /// ```
    pub fn resolve_for(self, nu: usize, free_root: bool) -> ForwardDynamics {
        let max = if free_root {
            AUTO_MASS_MATRIX_MAX_NU_FREE_ROOT
        } else {
            AUTO_MASS_MATRIX_MAX_NU
        };
        match self {
            ForwardDynamics::Auto if nu <= max => ForwardDynamics::MassMatrix,
            ForwardDynamics::Auto => ForwardDynamics::ArticulatedBody,
            other => other,
        }
    }
}
