//! Central-body gravity: point-mass attraction, the gravity-gradient torque
//! on every body's inertia, and optionally the J2 zonal term.
//!
//! # The potential
//! Let `c` be the centre of the central body (an inertial point, default the
//! origin), `μ` its gravitational parameter (m³/s²), and for body `k` let
//! `r = r_k − c` be the vector (E components, m) from `c` to the body's mass
//! centre, `r = |r|`, `r̂ = r / r`, `m` the body's mass and `I` its central
//! inertia tensor in E components (`I = R I_body Rᵀ`). [`CentralGravity`]
//! gives each body the potential energy (J)
//!
//! ```text
//! V_k = − μ m / r                                          (point mass)
//!       − μ / (2 r³) (tr I − 3 r̂ᵀ I r̂)                    (MacCullagh, 2nd order)
//!       + μ m J2 R_e² / (2 r³) (3 z² / r² − 1)             (J2, on the point mass)
//! ```
//!
//! with `z = r · e3` (the pole along the inertial z axis) and `R_e` the
//! equatorial radius; the model's potential is `V = Σ_k V_k`. The force on
//! body `k` (at its mass centre) is `F = −∂V_k/∂r` and the torque is
//! `T = −∂V_k/∂θ` for a small rotation `θ` of the body
//! (`δI = [δθ]× I − I [δθ]×`):
//!
//! ```text
//! F = − μ m r / r³
//!     − 3μ / (2 r⁵) [ (tr I − 5 r̂ᵀ I r̂) r + 2 I r ]
//!     + 3 μ m J2 R_e² / (2 r⁵) [ (5 z² / r² − 1) r − 2 z e3 ]
//! T =   3μ / r³ · r̂ × (I r̂)
//! ```
//!
//! Because the force and the torque come from one potential, `T + V` (kinetic
//! plus potential) changes only by the work of the prescribed-motion drives,
//! and since `r × F_MacCullagh = −T` and the point-mass force is central,
//! the total angular momentum about `c` is conserved exactly by the model
//! (with J2, its component along the pole: `V` is axisymmetric about e3
//! through `c`). The second-order term of the force is tiny (about
//! `(ρ/r)²` of the point-mass force for a body of size `ρ`, below a double's
//! resolution of it in low orbit) but it is kept, so that the conservation
//! laws hold for the model as stated.
//!
//! # Order of approximation
//! - The expansion of each body's potential in its size `ρ` over the distance
//!   `r` is truncated after the second order (MacCullagh's formula): the
//!   neglected terms are `O(μ m ρ³ / r⁴)`, relative `O((ρ/r)³)`.
//! - J2 acts on the point mass only: its coupling with the inertia,
//!   relative `O(J2 (R_e/r)² (ρ/r)²)` of the point-mass term, and all
//!   higher zonal and tesseral harmonics are omitted.
//! - The central body is inertial (it does not move); the pole is the
//!   inertial e3 axis (an Earth-centred inertial frame).
//!
//! # Units, frames, digits
//! SI units; every vector in inertial (E) components. Bodies 7e6 m from `c`
//! move by millimetres relative to each other: each `r` is formed as
//! `(O' − c) + r_k'` from the computation origin `O'` and the mass centre
//! relative to it (see [`Kinematics::computation_origin`]), and the torque
//! is evaluated in body components (`r_b = Rᵀ r`, `T = R (r_b × I_body r_b)
//! 3μ/r⁵`), so it is as accurate as if the frame were centred at the body.
//!
//! # Free fall (body 0 on a free joint)
//! In the tree's own solves ([`Model::udot`](crate::Model::udot), the
//! [`Model::dynamics`](crate::Model::dynamics) view) of a model whose body 0
//! is on a free joint to the ground, the field on body 0's subtree is taken
//! relative to the frame falling with O': with `d = O' − c` and
//! `g_0 = −μ d / d³` the frame's acceleration, each body receives the
//! point-mass force less its share of the uniform field,
//!
//! ```text
//! F' = −μ m (r/r³ − d/d³) = −μ m [ s/r³ + d (d − r)(d² + d r + r²) / (r³ d³) ],
//! d − r = −(2 d·s + s·s) / (d + r),   s = r − d (the mass centre relative to O')
//! ```
//!
//! formed from `s` alone, without cancellation; the solve finds du/dt
//! relative to the frame and adds `g_0` to the root's translation rates (a
//! uniform acceleration of the subtree is exactly that change of them). So
//! no force of the size of the weight, nor its moment about O', is formed:
//! 0.2 m off a 830 kg satellite's mass centre that moment is 1.5e3 N m
//! against a 1e-4 N m gradient torque, and its round-off was 1e-9 of the
//! angular acceleration. The gradient force and torque and J2 (about 1e-3
//! of the weight) are applied whole; bodies outside body 0's subtree, the
//! constrained equations ([`constraints`](crate::constraints)), [`body_load`](CentralGravity::body_load)
//! and the potential energy use the whole field. The
//! [`Dynamics`](crate::Dynamics) view reports the whole generalized forces
//! and drive forces (the frame's share is added back after the solve).
//!
//! ```
//! use kane::gravity::{CentralGravity, GravityGradient, J2};
//! use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
//! use nalgebra::Vector3;
//! let mut b = ModelBuilder::new();
//! b.add_body(
//!     Body::cuboid("sat", 10.0, Vector3::new(1.0, 0.4, 0.2))?,
//!     Parent::Ground,
//!     Joint::free("float"),
//! )?;
//! b.add_force(CentralGravity::default().with_j2(J2::earth()));
//! let model = b.build()?;
//! let mut ws = Workspace::new(&model);
//! let q = [7.0e6, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
//! let mut udot = [0.0; 6];
//! model.udot(&mut ws, 0.0, &q, &[0.0; 6], &mut udot)?;
//! // About μ/r² toward the centre (J2 adds a little at the equator).
//! assert!((udot[0] + 3.986004418e14 / 49.0e12).abs() < 0.02);
//! # let _ = GravityGradient::Off;
//! # Ok::<(), kane::Error>(())
//! ```
//!
//! # Orbital speeds
//! The core forms its velocity-product wrenches without the term
//! `v × (m v)`, which cancels only in exact arithmetic: formed in floating
//! point it left a torque of order `m |v|² ε` (1e-8 rad/s² on a 10 kg
//! body at 7.5 km/s, comparable to a small pitch libration's torque). A
//! body that translates at orbital speed without rotating has exactly zero
//! angular acceleration (`free_body_at_orbital_speed_has_no_spurious_angular_acceleration`
//! in `tests/gravity.rs`). With body 0 on a free joint the dynamics are
//! evaluated in a frame translating with it (see the
//! [`kinematics`](crate::kinematics) module docs), so the remaining products
//! of the orbital velocity with the rotation are not formed either: a
//! satellite 6,900 km from the centre with its origin 0.1-0.3 m off its
//! mass centre has its angular acceleration within 1e-15 of Euler's
//! equations about the mass centre, and its attitude over two orbits within
//! 3e-13 rad of a Newton-Euler reference at rtol 1e-13
//! (`tests/orbit_accuracy.rs`).

use nalgebra::Vector3;

use crate::kinematics::Kinematics;
use crate::model::force::{ForceAccumulator, ForceElement};
use crate::model::{BuildError, EvalError};

/// The Earth's gravitational parameter μ, m³/s² (EGM96 / WGS 84).
pub const EARTH_MU: f64 = 3.986004418e14;

/// The Earth's J2 zonal coefficient (dimensionless, EGM96 unnormalized).
pub const EARTH_J2: f64 = 1.08262668e-3;

/// The Earth's equatorial radius, m (WGS 84).
pub const EARTH_EQUATORIAL_RADIUS: f64 = 6378137.0;

/// Whether the second-order (MacCullagh) term of each body's potential, with
/// its gravity-gradient torque, is included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GravityGradient {
    /// Point-mass term plus the second-order term: gravity-gradient torque
    /// `3μ/r³ r̂ × I r̂` and the matching force (the default).
    #[default]
    SecondOrder,
    /// Point-mass attraction only: no torque.
    Off,
}

/// The J2 zonal harmonic of the central body, pole along inertial e3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2 {
    j2: f64,
    equatorial_radius: f64,
}

impl J2 {
    /// The Earth's: `J2 = 1.08262668e-3`, `R_e = 6378137 m`.
    pub fn earth() -> J2 {
        J2 {
            j2: EARTH_J2,
            equatorial_radius: EARTH_EQUATORIAL_RADIUS,
        }
    }

    /// A J2 term with coefficient `j2` (dimensionless; positive for an oblate
    /// body) and equatorial radius `equatorial_radius` (m). Errors name a
    /// non-finite `j2` or a radius that is not finite and positive.
    pub fn new(j2: f64, equatorial_radius: f64) -> Result<J2, BuildError> {
        if !j2.is_finite() {
            return Err(invalid("j2", j2, "must be finite"));
        }
        if !(equatorial_radius.is_finite() && equatorial_radius > 0.0) {
            return Err(invalid(
                "equatorial_radius",
                equatorial_radius,
                "must be finite and positive",
            ));
        }
        Ok(J2 {
            j2,
            equatorial_radius,
        })
    }

    /// The coefficient J2.
    pub fn j2(&self) -> f64 {
        self.j2
    }

    /// The equatorial radius, m.
    pub fn equatorial_radius(&self) -> f64 {
        self.equatorial_radius
    }
}

impl Default for J2 {
    fn default() -> J2 {
        J2::earth()
    }
}

/// Central-body gravity on every body of the model (see the module docs for
/// the potential, the force and torque, and the order of approximation).
///
/// `Default` is the Earth's point mass with gravity-gradient torques, centred
/// at the inertial origin, without J2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentralGravity {
    mu: f64,
    center: Vector3<f64>,
    gradient: GravityGradient,
    j2: Option<J2>,
}

impl Default for CentralGravity {
    fn default() -> CentralGravity {
        CentralGravity {
            mu: EARTH_MU,
            center: Vector3::zeros(),
            gradient: GravityGradient::SecondOrder,
            j2: None,
        }
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> BuildError {
    BuildError::InvalidParameter {
        context: "central gravity".into(),
        name,
        value,
        reason,
    }
}

impl CentralGravity {
    /// The Earth's field ([`Default`]).
    pub fn earth() -> CentralGravity {
        CentralGravity::default()
    }

    /// A central body with gravitational parameter `mu` (m³/s²), otherwise
    /// as the default. Errors: `mu` not finite and positive.
    pub fn new(mu: f64) -> Result<CentralGravity, BuildError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(invalid("mu", mu, "must be finite and positive"));
        }
        Ok(CentralGravity {
            mu,
            ..CentralGravity::default()
        })
    }

    /// Places the central body's centre at the inertial point `center` (m, E
    /// components). Errors: a non-finite component.
    pub fn with_center(self, center: Vector3<f64>) -> Result<CentralGravity, BuildError> {
        if let Some(&v) = center.iter().find(|v| !v.is_finite()) {
            return Err(invalid("center", v, "must be finite"));
        }
        Ok(CentralGravity { center, ..self })
    }

    /// Includes or drops the second-order term (the gravity-gradient torque).
    pub fn with_gradient(self, gradient: GravityGradient) -> CentralGravity {
        CentralGravity { gradient, ..self }
    }

    /// Adds the J2 term `j2` (pole along inertial e3; a [`J2`] is valid by
    /// construction).
    pub fn with_j2(self, j2: J2) -> CentralGravity {
        CentralGravity {
            j2: Some(j2),
            ..self
        }
    }

    /// Drops the J2 term.
    pub fn without_j2(self) -> CentralGravity {
        CentralGravity { j2: None, ..self }
    }

    /// The gravitational parameter μ, m³/s².
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// The central body's centre, m, E components.
    pub fn center(&self) -> Vector3<f64> {
        self.center
    }

    /// Whether the gravity-gradient term is included.
    pub fn gradient(&self) -> GravityGradient {
        self.gradient
    }

    /// The J2 term, if any.
    pub fn j2(&self) -> Option<J2> {
        self.j2
    }

    /// The vector from the centre to each body's mass centre, formed from
    /// the computation origin so that no relative digit is lost.
    fn radius(
        &self,
        kin: &Kinematics<'_>,
        offset: &Vector3<f64>,
        body: crate::BodyId,
    ) -> Result<(Vector3<f64>, f64), EvalError> {
        let r = offset + kin.center_of_mass_relative(body)?;
        let r2 = r.norm_squared();
        // A body at the centre (or one whose r² overflows) has no field.
        if !(r2.is_finite() && r2 > 0.0) {
            return Err(EvalError::NonFiniteInput {
                source_name: format!(
                    "central gravity on body `{}` (at distance {} m from the centre)",
                    kin.model().body(body)?.name(),
                    r2.sqrt()
                ),
                t: kin.time(),
            });
        }
        Ok((r, r2.sqrt()))
    }

    /// Force (N) and torque (N m) on `body`, E components, and its potential
    /// energy (J): the formulas of the module docs.
    pub fn body_load(
        &self,
        kin: &Kinematics<'_>,
        body: crate::BodyId,
    ) -> Result<(Vector3<f64>, Vector3<f64>, f64), EvalError> {
        let offset = kin.computation_origin() - self.center;
        self.load_at(kin, &offset, body, None)
    }

    /// The load of [`body_load`](Self::body_load); with `free_fall`
    /// (`1/|d|³` for `d = offset`, the vector from the centre to O') the
    /// point-mass force is taken relative to the frame falling with O',
    /// `−μ m (r/r³ − d/d³)`, formed from the mass centre's offset `s = r − d`
    /// from O' alone (see [`tidal`]).
    fn load_at(
        &self,
        kin: &Kinematics<'_>,
        offset: &Vector3<f64>,
        body: crate::BodyId,
        free_fall: Option<f64>,
    ) -> Result<(Vector3<f64>, Vector3<f64>, f64), EvalError> {
        let (r, rn) = self.radius(kin, offset, body)?;
        let b = kin.model().body(body)?;
        let m = b.mass();
        let mu = self.mu;
        let inv_r = 1.0 / rn;
        let inv_r3 = inv_r * inv_r * inv_r;
        let mut force = match free_fall {
            Some(inv_d3) => {
                let s = kin.center_of_mass_relative(body)?;
                tidal(offset, &s, rn, inv_r3, inv_d3) * (-mu * m)
            }
            None => r * (-mu * m * inv_r3),
        };
        let mut potential = -mu * m * inv_r;
        let mut torque = Vector3::zeros();
        if self.gradient == GravityGradient::SecondOrder {
            // Body components: the inertia is given there, and r̂ᵀ I r̂ and
            // r̂ × I r̂ need no rotated tensor.
            let rot = kin.rotation(body)?;
            let r_hat_b = rot.inverse_transform_vector(&(r * inv_r));
            let i_body = b.inertia();
            let i_r_b = i_body * r_hat_b;
            let trace = i_body.trace();
            let rir = r_hat_b.dot(&i_r_b);
            let i_r_hat = rot * i_r_b;
            // −∂V₂/∂r = −3μ/(2r⁴) [(tr I − 5 r̂ᵀIr̂) r̂ + 2 I r̂]
            let k4 = 1.5 * mu * inv_r3 * inv_r;
            force -= (r * inv_r * (trace - 5.0 * rir) + i_r_hat * 2.0) * k4;
            torque = rot * r_hat_b.cross(&i_r_b) * (3.0 * mu * inv_r3);
            potential -= 0.5 * mu * inv_r3 * (trace - 3.0 * rir);
        }
        if let Some(j2) = &self.j2 {
            let z = r.z;
            let s = z * inv_r; // sine of the latitude
            let re2 = j2.equatorial_radius * j2.equatorial_radius;
            let k = mu * m * j2.j2 * re2 * inv_r3;
            // 3μmJ2Re²/(2r⁴) [(5 s² − 1) r̂ − 2 s e3]
            let c = 1.5 * k * inv_r;
            force += (r * inv_r * (5.0 * s * s - 1.0) - Vector3::z() * (2.0 * s)) * c;
            potential += 0.5 * k * (3.0 * s * s - 1.0);
        }
        Ok((force, torque, potential))
    }
}

impl ForceElement for CentralGravity {
    fn accumulate(
        &self,
        kin: &Kinematics<'_>,
        forces: &mut ForceAccumulator<'_>,
    ) -> Result<(), EvalError> {
        let offset = kin.computation_origin() - self.center;
        // In a free-falling frame (body 0 on a free joint), the field's
        // value at O' is the frame's acceleration and only its difference
        // acts on body 0's subtree: no force of the size of the weight is
        // formed, nor its moment about O' (0.2 m off a 830 kg satellite's
        // mass centre that moment is 1e3 N m against a 1e-4 N m gradient
        // torque, and its round-off was 1e-10 of the angular acceleration).
        let d2 = offset.norm_squared();
        let free_fall = (forces.free_fall() && d2.is_finite() && d2 > 0.0).then(|| {
            let d = d2.sqrt();
            1.0 / (d2 * d)
        });
        if let Some(inv_d3) = free_fall {
            forces.add_frame_acceleration(&(offset * (-self.mu * inv_d3)));
        }
        let model = kin.model();
        for body in model.body_ids() {
            let in_frame = free_fall.filter(|_| model.supports(0, body.index));
            let (f, t, _) = self.load_at(kin, &offset, body, in_frame)?;
            forces.add_force_at_center_of_mass(body, &f)?;
            if self.gradient == GravityGradient::SecondOrder {
                forces.add_torque(body, &t)?;
            }
        }
        Ok(())
    }

    fn potential_energy(&self, kin: &Kinematics<'_>) -> Result<Option<f64>, EvalError> {
        let offset = kin.computation_origin() - self.center;
        let mut v = 0.0;
        for body in kin.model().body_ids() {
            v += self.load_at(kin, &offset, body, None)?.2;
        }
        Ok(Some(v))
    }

    fn is_gravity(&self) -> bool {
        true
    }
}

/// `r/r³ − d/d³` for `r = d + s` with `|s| ≪ |d|`, without cancellation:
/// `s/r³ + d (1/r³ − 1/d³)` with
/// `1/r³ − 1/d³ = (d − r)(d² + d r + r²) / (r³ d³)` and
/// `d − r = −(2 d·s + s·s) / (d + r)`, every factor formed from `s`.
/// `rn = |r|`, `inv_r3 = 1/r³`, `inv_d3 = 1/d³`.
fn tidal(d: &Vector3<f64>, s: &Vector3<f64>, rn: f64, inv_r3: f64, inv_d3: f64) -> Vector3<f64> {
    let dn = d.norm();
    let d_minus_r = -(2.0 * d.dot(s) + s.norm_squared()) / (dn + rn);
    let k = d_minus_r * (dn * dn + dn * rn + rn * rn) * inv_r3 * inv_d3;
    s * inv_r3 + d * k
}
