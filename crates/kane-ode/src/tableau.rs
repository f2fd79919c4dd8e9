//! Butcher tableaux of explicit embedded Runge–Kutta pairs, as typed data.

/// The coefficients of an explicit Runge–Kutta method with `S` stages and an
/// embedded error estimate, plus the method's dense-output coefficients `D`.
///
/// Stage i (0-based) is k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j); the
/// propagated solution is y + h Σ b_i k_i, the embedded one y + h Σ b̂_i k_i,
/// and the local error estimate h Σ e_i k_i with e = b − b̂ (kept as its own
/// rational constants rather than subtracted at run time, to avoid
/// cancellation). With `fsal` (first same as last) the last row of `a`
/// equals `b` and c = 1: the last stage is f at the new solution and becomes
/// the first stage of the next step. `a` is strictly lower triangular (the
/// entries on and above the diagonal are 0). The order conditions of each
/// tableau are checked in `tests/ode_tableau.rs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize, D = ()> {
    /// Nodes c_i.
    pub c: [f64; S],
    /// Runge–Kutta matrix a_ij (row i = stage, j < i).
    pub a: [[f64; S]; S],
    /// Weights b_i of the propagated solution (local extrapolation).
    pub b: [f64; S],
    /// Weights b̂_i of the embedded solution.
    pub b_hat: [f64; S],
    /// Error weights e_i = b_i − b̂_i.
    pub e: [f64; S],
    /// Order of the propagated solution.
    pub order: u32,
    /// Order of the embedded solution (the error estimate's order is this
    /// plus one less than `order`; the step-size exponent is
    /// 1/(embedded_order + 1)).
    pub embedded_order: u32,
    /// Whether the last stage is first same as last.
    pub fsal: bool,
    /// The method's dense-output coefficients.
    pub dense: D,
}

/// Pads the rows of a strictly lower-triangular `S x (S−1)` matrix to
/// `S x S` (a const helper for writing tableaux compactly).
pub(crate) const fn pad_rows<const S: usize, const M: usize>(a: [[f64; M]; S]) -> [[f64; S]; S] {
    let mut out = [[0.0; S]; S];
    let mut i = 0;
    while i < S {
        let mut j = 0;
        while j < M {
            out[i][j] = a[i][j];
            j += 1;
        }
        i += 1;
    }
    out
}
