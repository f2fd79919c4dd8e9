//! The Dormand–Prince 5(4) tableau (DOPRI5: Dormand & Prince 1980; Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, Table II.5.2), the coefficients of
//! [`Dopri5`](crate::Dopri5) and [`Ode45`](crate::Ode45): the arrays [`C`],
//! [`A`], [`B`], [`B_HAT`], [`E`], the dense-output coefficients [`D`], and
//! all of them as one [`Tableau`] ([`TABLEAU`]), so that the order
//! conditions can be checked (`tests/ode_tableau.rs`).

use crate::tableau::{Tableau, pad_rows};

/// Nodes c_i of the seven stages (c_6 = c_7 = 1).
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Runge–Kutta matrix a_ij (row i = stage, j < i). Row 7 equals [`B`]:
/// the last stage is evaluated at the new solution (first same as last).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Weights b_i of the fifth-order solution that is propagated (local
/// extrapolation).
pub const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Weights b̂_i of the embedded fourth-order solution.
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Error weights e_i = b_i − b̂_i, as in Hairer's DOPRI5 (kept separately
/// rather than subtracted at run time, to avoid cancellation).
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Hairer's dense-output coefficients d_i of the DOPRI5 continuous extension.
///
/// With θ = (t − t_n)/h, the fourth-order interpolant is
///
/// y(t_n + θh) = y_n + θ Δ + θ(1−θ) (h k_1 − Δ)
///   + θ²(1−θ) (Δ − h k_7 − (h k_1 − Δ)) + θ²(1−θ)² h Σ d_i k_i,
///
/// where Δ = y_{n+1} − y_n and k_1, k_7 are f at the *start* and the end of
/// the step, which is why these terms are formed before the FSAL swap.
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The DOPRI5 tableau (7 stages, FSAL) with its dense-output weights [`D`].
pub const TABLEAU: Tableau<7, [f64; 7]> = Tableau {
    c: C,
    a: pad_rows(A),
    b: B,
    b_hat: B_HAT,
    e: E,
    order: 5,
    embedded_order: 4,
    fsal: true,
    dense: D,
};
