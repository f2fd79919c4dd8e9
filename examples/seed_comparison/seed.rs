//! **The seed's model, not kane's**: the MATLAB function `spaceRobot` of the
//! seed document (`/shared/seed/000_ccfc616b02faa0da.txt`, appendix lines
//! 139-203) and its verification (lines 99-110), transcribed as printed,
//! with every error kept, so that its Table 1 can be reproduced. It is wrong
//! physics (SPACE_ROBOT.md, "Where the seed is wrong"): wrong inertias,
//! translation frozen, Euler angles integrated with body rates, Euler rates
//! integrated as if they were du/dt, `E·rhs` instead of solving `E du/dt =
//! rhs`. Do not use it for anything but this comparison.
//!
//! The OCR'd code is read as ODE45.md states: `gamma\_delta` and
//! `gamma—delta` are `gamma-delta`, `qamma` is `gamma`, the wrapped
//! `cos)(tz)` is `cos(tz)`, dzdt(12)'s garbled line is
//! `beta/80*((gamma-delta)*u4^2 - gamma*u5^2 - delta*u6^2)`, and the u6 term
//! of dzdt(11) uses `sin(tz)` as printed.

use kane::ode::{OdeError, OdeSystem};

/// `RelTol` of the seed's `odeset`.
pub const REL_TOL: f64 = 1e-8;
/// `AbsTol` of the seed's `odeset`.
pub const ABS_TOL: f64 = 1e-10;
/// End of the seed's `tspan = [0, 300]`, s.
pub const T_END: f64 = 300.0;

/// The seed's state z (12 components): position (its "km"), body 1-2-3
/// Euler angles (phi, theta, psi), velocity, and what its code treats as the
/// Euler-angle rates.
pub fn initial_state() -> Vec<f64> {
    vec![
        5681.0,
        3161.0,
        4437.0,
        45.0f64.to_radians(),
        (-84.0f64).to_radians(),
        6.0f64.to_radians(),
        2.0,
        4.0,
        1.0,
        0.45,
        0.03,
        -0.020,
    ]
}

/// The seed's "angular momentum" `L = (I1 + I2 + I3) z(10:12)` with its
/// inertias (M = 5, L = 1): `ml·diag(1/125, 13/125, 13/125)`,
/// `ml·diag(1/12, 0, 1/12)`, `ml·diag(1/12, 1/12, 0)`.
pub fn angular_momentum(z: &[f64]) -> [f64; 3] {
    let ml = 5.0 * 1.0f64.powi(2);
    let i = [
        ml * (1.0 / 125.0) + ml * (1.0 / 12.0) + ml * (1.0 / 12.0),
        ml * (13.0 / 125.0) + 0.0 + ml * (1.0 / 12.0),
        ml * (13.0 / 125.0) + ml * (1.0 / 12.0) + 0.0,
    ];
    [i[0] * z[9], i[1] * z[10], i[2] * z[11]]
}

/// The seed's `spaceRobot(t, z, params)` with its `params`.
#[derive(Debug, Clone)]
pub struct SeedSpaceRobot {
    theta_y0: f64,
    theta_z0: f64,
    omega_y: f64,
    omega_z: f64,
}

impl Default for SeedSpaceRobot {
    fn default() -> Self {
        SeedSpaceRobot {
            theta_y0: 20.0f64.to_radians(),
            theta_z0: (-10.0f64).to_radians(),
            omega_y: 1.5,
            omega_z: 0.8,
        }
    }
}

impl OdeSystem for SeedSpaceRobot {
    fn dim(&self) -> usize {
        12
    }

    // Transcribed term by term; the seed's grouping is kept on purpose.
    #[allow(clippy::many_single_char_names)]
    fn rhs(&mut self, t: f64, z: &[f64], dzdt: &mut [f64]) -> Result<(), OdeError> {
        let (ty0, wy, tz0, wz) = (self.theta_y0, self.omega_y, self.theta_z0, self.omega_z);
        let ty = ty0 * (wy * t).sin();
        let tz = tz0 * (1.0 - (wz * t).cos());
        let dtz = tz0 * wz * (wz * t).sin();
        let ddtz = tz0 * wz.powi(2) * (wz * t).cos();

        let (q5, q6) = (z[4], z[5]);
        let (u1, u2, u3) = (z[6], z[7], z[8]);
        let (q4dot, q5dot, q6dot) = (z[9], z[10], z[11]);
        let u4 = q4dot * q5.cos() * q6.cos() + q5dot * q6.sin();
        let u5 = -q4dot * q5.cos() * q6.sin() + q5dot * q6.cos();
        let u6 = q4dot * q5.sin() + q6dot;

        dzdt[..6].copy_from_slice(&[u1, u2, u3, u4, u5, u6]);

        let beta = 5.0 * tz.sin() + 1.0;
        let gamma = 1.0 - tz.cos();
        let delta = 1.0 - ty.cos();
        let (sty, stz, ctz) = (ty.sin(), tz.sin(), tz.cos());

        let e = [
            [
                beta.powi(2) / 400.0 - 131.0 / 750.0,
                beta * gamma / 80.0,
                sty * gamma / 16.0,
            ],
            [
                beta * (gamma - delta) / 80.0,
                gamma * (gamma - delta) / 16.0 + 281.0 / 1500.0 * delta,
                beta * sty / 80.0,
            ],
            [
                0.0,
                0.0,
                gamma.powi(2) / 16.0 - beta.powi(2) / 300.0 - gamma * delta / 16.0 - 281.0 / 1500.0,
            ],
        ];

        dzdt[6..9].fill(0.0);
        let r10 = beta * dtz / 80.0 * (2.0 * ctz * u4 + 2.0 * stz * u5 + sty * u6)
            + sty * stz * dtz / 8.0 * u6
            + sty * gamma / 16.0 * u4 * u5
            + beta.powi(2) / 400.0 * u5 * u6
            - beta * gamma / 80.0 * u6 * u4
            + sty * beta / 80.0 * (u4.powi(2) + u6.powi(2))
            + sty / 16.0 * (2.0 * stz * dtz.powi(2) - ctz * ddtz);
        let r11 = (gamma - delta) * dtz / 8.0 * (ctz * u4 + stz * u5)
            + stz / 16.0 * (gamma * dtz - 2.0 * ctz * dtz) * u6
            + sty * beta / 80.0 * u4 * u5
            + beta * (gamma - delta) / 80.0 * u5 * u6
            + (19.0 / 1500.0 - gamma * (gamma - delta) / 16.0) * u6 * u4
            + sty * gamma / 16.0 * (u5.powi(2) + u6.powi(2))
            + sty * (ctz * dtz.powi(2) + stz * ddtz) / 16.0;
        let r12 = 1.0 / 80.0
            * (dtz * beta * (gamma - delta) + 10.0 * stz * dtz * (gamma - delta)
                - 5.0 * dtz * beta * gamma
                + 10.0 * ctz * dtz * beta)
            * u6
            + (gamma.powi(2) / 16.0 - beta.powi(2) / 400.0 - gamma * delta / 16.0 - 19.0 / 1500.0)
                * u4
                * u5
            + beta / 80.0
                * ((gamma - delta) * u4.powi(2) - gamma * u5.powi(2) - delta * u6.powi(2))
            + beta / 80.0 * (2.0 * ctz * dtz.powi(2) + stz * ddtz)
            + (2.0 * stz * dtz.powi(2) - ctz * ddtz) * (gamma - delta) / 16.0;

        // dzdt(10:12) = E * dzdt(10:12): the seed multiplies by E.
        let r = [r10, r11, r12];
        for (k, row) in e.iter().enumerate() {
            dzdt[9 + k] = row[0] * r[0] + row[1] * r[1] + row[2] * r[2];
        }
        Ok(())
    }
}
