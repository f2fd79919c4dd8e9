//! Conservation diagnostics: centre of mass, momentum, energy, and their rates.
//!
//! All vectors are in inertial (E) components. Sums over bodies are formed
//! from positions relative to the computation origin O' (see
//! [`Kinematics::computation_origin`]), so a system far from the inertial
//! origin (a satellite 7871 km from Earth's centre) keeps every digit of its
//! relative motion:
//!
//! ```text
//! P   = Σ_k m_k v_k
//! H_C = Σ_k [ m_k (r_k − r_C) × (v_k − v_C) + I_k ω_k ]      (about the system centre of mass C)
//! T   = ½ Σ_k [ m_k v_k · v_k + ω_k · I_k ω_k ]
//! ```
//!
//! Angular momentum about a far-away point is dominated by `r_C × P` and hides
//! errors in the relative motion: prefer [`Kinematics::angular_momentum_about_center_of_mass`].

use nalgebra::{Matrix3, Vector3};

use crate::equations::Dynamics;
use crate::kinematics::Kinematics;
use crate::model::BodyId;
use crate::model::EvalError;

impl Kinematics<'_> {
    /// Relative (to O') system centre of mass and its velocity.
    fn com_relative(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut r = Vector3::zeros();
        let mut v = Vector3::zeros();
        for (k, b) in self.model.bodies.iter().enumerate() {
            r += self.buf.com[k] * b.mass();
            v += self.buf.twist[k].velocity_at(&self.buf.com[k]) * b.mass();
        }
        let m = self.model.total_mass();
        (r / m, v / m)
    }

    /// Absolute position of the system centre of mass, m.
    pub fn system_center_of_mass(&self) -> Vector3<f64> {
        self.buf.origin + self.com_relative().0
    }

    /// Velocity of the system centre of mass, m/s.
    pub fn system_center_of_mass_velocity(&self) -> Vector3<f64> {
        self.com_relative().1
    }

    /// Total linear momentum `P = Σ m_k v_k`, kg m/s.
    pub fn linear_momentum(&self) -> Vector3<f64> {
        self.com_relative().1 * self.model.total_mass()
    }

    /// Total angular momentum about the system centre of mass,
    /// `H_C = Σ m_k (r_k − r_C) × (v_k − v_C) + I_k ω_k`, kg m²/s.
    pub fn angular_momentum_about_center_of_mass(&self) -> Vector3<f64> {
        let (r_c, v_c) = self.com_relative();
        let mut h = Vector3::zeros();
        for (k, b) in self.model.bodies.iter().enumerate() {
            let tw = &self.buf.twist[k];
            let c = &self.buf.com[k];
            h += (c - r_c).cross(&(tw.velocity_at(c) - v_c)) * b.mass()
                + self.buf.inertia_world[k] * tw.ang;
        }
        h
    }

    /// Total angular momentum about the fixed point `point` (absolute, m):
    /// `H_P = H_C + (r_C − P) × P_total`, kg m²/s.
    pub fn angular_momentum_about(&self, point: &Vector3<f64>) -> Vector3<f64> {
        let (r_c, v_c) = self.com_relative();
        let arm = (self.buf.origin - point) + r_c;
        self.angular_momentum_about_center_of_mass() + arm.cross(&(v_c * self.model.total_mass()))
    }

    /// Kinetic energy `T = ½ Σ (m_k v_k · v_k + ω_k · I_k ω_k)`, J.
    pub fn kinetic_energy(&self) -> f64 {
        let mut t = 0.0;
        for (k, b) in self.model.bodies.iter().enumerate() {
            let tw = &self.buf.twist[k];
            let v = tw.velocity_at(&self.buf.com[k]);
            t += b.mass() * v.dot(&v) + tw.ang.dot(&(self.buf.inertia_world[k] * tw.ang));
        }
        0.5 * t
    }

    /// Total potential energy of the conservative force elements, J.
    pub fn potential_energy(&self) -> Result<f64, EvalError> {
        let mut v = 0.0;
        for element in &self.model.forces {
            v += element.potential_energy(self)?.unwrap_or(0.0);
        }
        Ok(v)
    }

    /// Total mechanical energy `T + V` (kinetic plus the potential energy of
    /// the conservative force elements), J. Conserved when every force
    /// element is conservative and no joint is prescribed.
    pub fn total_energy(&self) -> Result<f64, EvalError> {
        Ok(self.kinetic_energy() + self.potential_energy()?)
    }

    /// Linear momentum of body `body` alone, `m v_c` (v_c the velocity of
    /// its mass centre), kg m/s, E components.
    pub fn body_linear_momentum(&self, body: BodyId) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist[k].velocity_at(&self.buf.com[k]) * self.model.bodies[k].mass())
    }

    /// Angular momentum of body `body` alone about the fixed point `point`
    /// (absolute position, m, E components):
    /// `H_P = I_c ω + (r_c − P) × m v_c`, kg m²/s, E components. The bodies'
    /// values sum to [`angular_momentum_about`](Self::angular_momentum_about).
    pub fn body_angular_momentum_about(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        let tw = &self.buf.twist[k];
        let c = &self.buf.com[k];
        // The arm from relative positions first: O' cancels between r_c and P.
        let arm = c + (self.buf.origin - point);
        Ok(self.buf.inertia_world[k] * tw.ang
            + arm.cross(&(tw.velocity_at(c) * self.model.bodies[k].mass())))
    }

    /// Inertia tensor of body `body` about its mass centre, in E (world-axis)
    /// components: `R I_c Rᵀ` with R the body's orientation, kg m².
    pub fn body_inertia_in_world(&self, body: BodyId) -> Result<Matrix3<f64>, EvalError> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.inertia_world[k])
    }
}

impl Dynamics<'_> {
    /// Rate of the total linear momentum, `dP/dt = Σ m_k a_k`, N.
    /// With no external forces it is zero to round-off.
    pub fn linear_momentum_rate(&self) -> Vector3<f64> {
        let model = self.kinematics().model;
        (0..model.bodies.len()).fold(Vector3::zeros(), |p, k| {
            p + self.com_acceleration(k) * model.bodies[k].mass()
        })
    }

    /// Rate of the angular momentum about the system centre of mass,
    /// `dH_C/dt = Σ [ m_k (r_k − r_C) × a_k + I_k α_k + ω_k × I_k ω_k ]`, N m.
    /// With no external forces it is zero to round-off.
    pub fn angular_momentum_rate_about_center_of_mass(&self) -> Vector3<f64> {
        let kin = self.kinematics();
        let (r_c, _) = kin.com_relative();
        let mut h = Vector3::zeros();
        for (k, body) in kin.model.bodies.iter().enumerate() {
            let w = kin.stage().twist[k].ang;
            let iw = &kin.stage().inertia_world[k];
            h += (kin.stage().com[k] - r_c).cross(&self.com_acceleration(k)) * body.mass()
                + iw * self.body_angular_acceleration(k)
                + w.cross(&(iw * w));
        }
        h
    }

    /// Rate of the kinetic energy, `dT/dt = Σ (m_k v_k · a_k + ω_k · I_k α_k)`, W.
    pub fn kinetic_energy_rate(&self) -> f64 {
        let kin = self.kinematics();
        let mut p = 0.0;
        for (k, body) in kin.model.bodies.iter().enumerate() {
            let tw = &kin.stage().twist[k];
            let v = tw.velocity_at(&kin.stage().com[k]);
            p += body.mass() * v.dot(&self.com_acceleration(k))
                + tw.ang
                    .dot(&(kin.stage().inertia_world[k] * self.body_angular_acceleration(k)));
        }
        p
    }

    /// Acceleration of the system centre of mass, m/s².
    pub fn system_center_of_mass_acceleration(&self) -> Vector3<f64> {
        self.linear_momentum_rate() / self.kinematics().model.total_mass()
    }
}
