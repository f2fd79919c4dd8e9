//! The simulation scenario: initial state, time span, tolerances.

use nalgebra::{UnitQuaternion, Vector3};

use crate::attitude::quaternion_from_euler_123;
use crate::error::Error;
use crate::model::BuildError;

#[cfg(doc)]
use super::{SimulationOptions, SpaceRobot};

/// The seed's simulation scenario (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Scenario {
    /// Satellite centre of mass at t = 0, m, E components.
    pub initial_position: Vector3<f64>,
    /// Satellite orientation at t = 0 (maps B components to E components).
    #[cfg_attr(feature = "serde", serde(with = "super::quaternion_wxyz"))]
    pub initial_orientation: UnitQuaternion<f64>,
    /// Satellite centre-of-mass velocity at t = 0, m/s, E components (u1..u3).
    pub initial_velocity: Vector3<f64>,
    /// Satellite angular velocity at t = 0, rad/s, B components (u4..u6).
    pub initial_angular_velocity: Vector3<f64>,
    /// Start time, s.
    pub t_start: f64,
    /// End time of the seed's run, s. [`SpaceRobot::simulate`] integrates to
    /// [`SimulationOptions::t_end`], whose default is this value.
    pub t_end: f64,
    /// Relative tolerance of the seed's `ode45` (the default of
    /// [`SimulationOptions::method`]).
    pub rtol: f64,
    /// Absolute tolerance of the seed's `ode45` (the default of
    /// [`SimulationOptions::method`]).
    pub atol: f64,
}

impl Scenario {
    /// The seed's scenario: r_B(0) = (5681, 3161, 4437) km, body 1-2-3 angles
    /// (45°, −84°, 6°), v = (2, 4, 1) m/s, ω = (0.45, 0.03, −0.02) rad/s in
    /// B, 0 to 300 s, RelTol 1e-8, AbsTol 1e-10.
    pub fn seed() -> Scenario {
        Scenario {
            initial_position: Vector3::new(5681e3, 3161e3, 4437e3),
            initial_orientation: quaternion_from_euler_123(
                45.0f64.to_radians(),
                (-84.0f64).to_radians(),
                6.0f64.to_radians(),
            ),
            initial_velocity: Vector3::new(2.0, 4.0, 1.0),
            initial_angular_velocity: Vector3::new(0.45, 0.03, -0.02),
            t_start: 0.0,
            t_end: 300.0,
            rtol: 1e-8,
            atol: 1e-10,
        }
    }

    /// The seed's robot in a circular orbit about a central body with
    /// gravitational parameter `mu` (m³/s², e.g.
    /// [`EARTH_MU`](crate::gravity::EARTH_MU)) centred at the inertial origin:
    /// the seed's position r0, attitude, body rates, arm motions and
    /// tolerances, and the satellite's velocity `sqrt(μ/|r0|)` along the
    /// direction of the seed's velocity with its component along r0 removed
    /// (so in the plane of r0 and the seed's velocity, perpendicular to r0).
    /// `t_end` is one Kepler period `2π sqrt(|r0|³/μ)` (6949.5 s for the
    /// Earth). The *satellite's* centre of mass is on the circular orbit: the
    /// system's centre of mass differs from it by the arms' offsets and
    /// rates (~0.1 m and ~0.1 m/s), so the system's orbit has an
    /// eccentricity of order 1e-5.
    ///
    /// Errors: `mu` not finite and positive.
    pub fn orbit(mu: f64) -> Result<Scenario, Error> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(Error::Build(BuildError::InvalidParameter {
                context: "space robot orbit scenario".into(),
                name: "mu",
                value: mu,
                reason: "must be finite and positive",
            }));
        }
        let seed = Scenario::seed();
        let r0 = seed.initial_position;
        let r_hat = r0.normalize();
        let v = seed.initial_velocity;
        let along = (v - r_hat * v.dot(&r_hat)).normalize();
        let r = r0.norm();
        Ok(Scenario {
            initial_velocity: along * (mu / r).sqrt(),
            t_end: 2.0 * std::f64::consts::PI * (r * r * r / mu).sqrt(),
            ..seed
        })
    }

    /// `q` at t = 0: position then quaternion (w, x, y, z).
    pub fn initial_q(&self) -> Vec<f64> {
        let p = &self.initial_position;
        let q = self.initial_orientation.quaternion();
        vec![p.x, p.y, p.z, q.w, q.i, q.j, q.k]
    }

    /// `u` at t = 0: (u1..u6).
    pub fn initial_u(&self) -> Vec<f64> {
        let v = &self.initial_velocity;
        let w = &self.initial_angular_velocity;
        vec![v.x, v.y, v.z, w.x, w.y, w.z]
    }

    /// The full state `y = (q, u)` at t = 0.
    pub fn initial_state(&self) -> Vec<f64> {
        let mut y = self.initial_q();
        y.extend(self.initial_u());
        y
    }
}
