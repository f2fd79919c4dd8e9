//! MATLAB's `ntrp45`: the dense output of [`Ode45`](crate::Ode45) on the
//! Dormand–Prince 5(4) stages ([`dopri5`](super::dopri5)).

/// MATLAB's `ntrp45` interpolation matrix BI (rows = the 7 stages, columns =
/// the coefficients of σ, σ², σ³, σ⁴), as printed in MATLAB's `ntrp45.m`.
pub const BI: [[f64; 4]; 7] = [
    [1.0, -183.0 / 64.0, 37.0 / 12.0, -145.0 / 128.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 1500.0 / 371.0, -1000.0 / 159.0, 1000.0 / 371.0],
    [0.0, -125.0 / 32.0, 125.0 / 12.0, -375.0 / 64.0],
    [0.0, 9477.0 / 3392.0, -729.0 / 106.0, 25515.0 / 6784.0],
    [0.0, -11.0 / 7.0, 11.0 / 3.0, -55.0 / 28.0],
    [0.0, 3.0 / 2.0, -4.0, 5.0 / 2.0],
];
