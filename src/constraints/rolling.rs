//! A thin disk (a knife-edge wheel) rolling without slip on a flat ground
//! plane.
//!
//! The wheel has centre `c`, unit axle `a` and radius `r`; the plane has the
//! upward unit normal `n` and lies at `n · p = h`. The contact point is the
//! lowest point of the rim,
//!
//! ```text
//! C = c − r d,    d = (n − (n·a) a) / |n − (n·a) a|        (d: the rim's "up" in the wheel plane)
//! ```
//!
//! with `n − (n·a) a` evaluated as `a × (n × a)` (the same for a unit axle):
//! the rotated axle is unit only to round-off, and the first form would put
//! that ε into the normal component of `d`, an error `r ε / |n − (n·a) a|`
//! in the contact height of a nearly flat wheel. The second keeps `C` exact
//! to round-off down to the `Degenerate` threshold (|n − (n·a) a| ≤ 1e-8).
//!
//! Rolling without slip means that the wheel's material point at `C`
//! has zero velocity, `v^C = v^c + ω × (C − c) = 0`, three rows:
//!
//! * `n · v^C = 0`, the derivative of the holonomic contact-height
//!   constraint `f = n · c − r |n − (n·a) a| − h = 0` (the contact point is
//!   the minimum of the height over the rim, so the height's rate is that of
//!   the material point there);
//! * `t_1 · v^C = 0`, `t_2 · v^C = 0` for two fixed directions in the
//!   plane: the nonholonomic no-slip conditions.
//!
//! Because `C` moves over the rim, the acceleration bias is not the material
//! point's: with `ρ = C − c = −r d`,
//!
//! ```text
//! d/dt v^C = a^c + ω̇ × ρ + ω × ρ̇,   ρ̇ = −r ḋ,   ḋ = (ṅ⊥ − d (d · ṅ⊥)) / |n⊥|,
//! ṅ⊥ = −(n · ȧ) a − (n · a) ȧ,   ȧ = ω × a
//! ```
//!
//! so `c_i = e_i · (a_0^C − ω × (ω × ρ) + ω × ρ̇)`, with `a_0^C` the
//! material point's acceleration at du/dt = 0. The multipliers are the
//! components of the ground's contact force on the wheel along `n`, `t_1`,
//! `t_2` (normal force and the two friction components): rolling without
//! slip does no work.

use nalgebra::Vector3;

use super::loop_closure::perpendiculars;
use super::reactions::Reaction;
use super::{Constraint, ConstraintError, ConstraintRows, RowTangents};
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::{BodyId, Model};

/// A thin disk rolling without slip on a flat ground plane: 1 holonomic row
/// (contact height) and 2 nonholonomic rows (no slip). See the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct RollingDisk {
    name: String,
    wheel: BodyId,
    center: Vector3<f64>,
    axis: Vector3<f64>,
    raw_axis: Vector3<f64>,
    radius: f64,
    normal: Vector3<f64>,
    raw_normal: Vector3<f64>,
    height: f64,
    t1: Vector3<f64>,
    t2: Vector3<f64>,
}

/// Geometry of the contact at one state, relative to O'.
struct Contact {
    point: Vector3<f64>,
    rho: Vector3<f64>,
    d: Vector3<f64>,
    a: Vector3<f64>,
    sin_tilt: f64,
}

impl RollingDisk {
    /// The disk of `radius` (m) with centre `center` and axle `axis` (both
    /// in `wheel`'s body frame) on the ground plane `z = 0` of E, whose
    /// upward normal is +z. The axle need not be unit; one whose norm is not
    /// above 1e-12 (or not finite) is refused by
    /// [`ConstraintSet::new`](super::ConstraintSet::new).
    pub fn new(
        name: impl Into<String>,
        wheel: BodyId,
        center: Vector3<f64>,
        axis: Vector3<f64>,
        radius: f64,
    ) -> RollingDisk {
        let n = axis.norm();
        RollingDisk {
            name: name.into(),
            wheel,
            center,
            axis: if n > 0.0 { axis / n } else { axis },
            raw_axis: axis,
            radius,
            normal: Vector3::z(),
            raw_normal: Vector3::z(),
            height: 0.0,
            t1: Vector3::x(),
            t2: Vector3::y(),
        }
    }

    /// Puts the ground plane at `normal · p = height` (m), `normal` the
    /// upward normal (E components; normalized). A normal whose norm is not
    /// above 1e-12 (or not finite) is refused by
    /// [`ConstraintSet::new`](super::ConstraintSet::new).
    pub fn on_plane(mut self, normal: Vector3<f64>, height: f64) -> RollingDisk {
        let n = normal.norm();
        self.raw_normal = normal;
        self.height = height;
        if n.is_finite() && n > 1e-12 {
            self.normal = normal / n;
            let (t1, t2) = perpendiculars(&self.normal);
            (self.t1, self.t2) = (t1, t2);
        }
        self
    }

    /// The wheel body.
    pub fn wheel(&self) -> BodyId {
        self.wheel
    }

    /// The upward normal of the plane and the two in-plane row directions
    /// (E components): the directions of the multipliers.
    pub fn directions(&self) -> [Vector3<f64>; 3] {
        [self.normal, self.t1, self.t2]
    }

    /// Absolute position of the contact point at the state of `kin`, m.
    pub fn contact_point(&self, kin: &Kinematics<'_>) -> Result<Vector3<f64>, Error> {
        Ok(kin.stage().origin + self.contact(kin)?.point)
    }

    fn contact(&self, kin: &Kinematics<'_>) -> Result<Contact, Error> {
        let k = self.wheel.index;
        let r = &kin.stage().rotation[k];
        let c = kin.stage().position[k] + r * self.center;
        let a = r * self.axis;
        // n⊥ as a × (n × a), not n − (n·a) a: |a| = 1 only to round-off,
        // which the latter puts into n⊥'s normal component (of size |n⊥|²),
        // 1e-12 m of contact height at |n⊥| = 1e-5 (see the module docs).
        let n_perp = a.cross(&self.normal.cross(&a));
        let s = n_perp.norm();
        // Below ~1e-8 the wheel lies flat and the contact point is undefined.
        if s.is_nan() || s <= 1e-8 {
            return Err(ConstraintError::Degenerate {
                constraint: self.name.clone(),
                reason: "the wheel's axle is normal to the ground (the wheel lies flat): no contact point",
            }
            .into());
        }
        let d = n_perp / s;
        let rho = -d * self.radius;
        Ok(Contact {
            point: c + rho,
            rho,
            d,
            a,
            sin_tilt: s,
        })
    }
}

impl Constraint for RollingDisk {
    fn name(&self) -> &str {
        &self.name
    }

    fn rows(&self) -> usize {
        3
    }

    fn holonomic_rows(&self) -> usize {
        1
    }

    fn check(&self, model: &Model) -> Result<(), ConstraintError> {
        let invalid = |reason: String| ConstraintError::InvalidDefinition {
            constraint: self.name.clone(),
            reason,
        };
        if let Err(e) = model.check_body(self.wheel) {
            // The model layer's message: a foreign id names both models.
            return Err(invalid(e.to_string()));
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(invalid(format!(
                "radius {} must be finite and positive",
                self.radius
            )));
        }
        if !self.center.iter().all(|x| x.is_finite()) {
            return Err(invalid(format!("center {:?} must be finite", self.center)));
        }
        for (what, v) in [("axis", self.raw_axis), ("plane normal", self.raw_normal)] {
            let n = v.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(invalid(format!("{what} {v:?} must be finite and non-zero")));
            }
        }
        if !self.height.is_finite() {
            return Err(invalid(format!(
                "plane height {} must be finite",
                self.height
            )));
        }
        Ok(())
    }

    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        let k = self.wheel.index;
        let c = self.contact(kin)?;
        let w = kin.stage().twist[k].ang;
        let a_dot = w.cross(&c.a);
        let n_perp_dot = -c.a * self.normal.dot(&a_dot) - a_dot * self.normal.dot(&c.a);
        let d_dot = (n_perp_dot - c.d * c.d.dot(&n_perp_dot)) / c.sin_tilt;
        let rho_dot = -d_dot * self.radius;
        // From the material point's bias to the moving contact point's.
        let correction = w.cross(&rho_dot) - w.cross(&w.cross(&c.rho));
        for (i, e) in [self.normal, self.t1, self.t2].iter().enumerate() {
            rows.add_point_velocity_rel(i, kin, k, &c.point, e, 1.0);
            *rows.bias_mut(i) += e.dot(&correction);
        }
        Ok(())
    }

    fn row_tangents(
        &self,
        kin: &Kinematics<'_>,
        tangents: &mut RowTangents<'_>,
    ) -> Result<(), Error> {
        let k = self.wheel.index;
        let c = self.contact(kin)?;
        let n = self.normal;
        let radius = self.radius;
        // The wheel's displacement: the axle turns, the centre moves, and
        // the contact point slides over the rim (δC = δc − r δd).
        let s = tangents.body_motion(k);
        let centre = c.point - c.rho;
        let da = s.ang.cross(&c.a);
        let dn_perp = da.cross(&n.cross(&c.a)) + c.a.cross(&n.cross(&da));
        let ds = c.d.dot(&dn_perp);
        let dd = (dn_perp - c.d * ds) / c.sin_tilt;
        let drho = -dd * radius;
        let dpoint = s.velocity_at(&centre) + drho;
        // The bias correction ω × ρ̇ − ω × (ω × ρ) of velocity_rows and its
        // tangent, term by term.
        let w = kin.stage().twist[k].ang;
        let dw = tangents.angular_velocity_tangent(k);
        let a_dot = w.cross(&c.a);
        let da_dot = dw.cross(&c.a) + w.cross(&da);
        let (na, dna) = (n.dot(&c.a), n.dot(&da));
        let (na_dot, dna_dot) = (n.dot(&a_dot), n.dot(&da_dot));
        let n_perp_dot = -c.a * na_dot - a_dot * na;
        let dn_perp_dot = -da * na_dot - c.a * dna_dot - da_dot * na - a_dot * dna;
        let proj = c.d.dot(&n_perp_dot);
        let dproj = dd.dot(&n_perp_dot) + c.d.dot(&dn_perp_dot);
        let d_dot = (n_perp_dot - c.d * proj) / c.sin_tilt;
        let dd_dot =
            (dn_perp_dot - dd * proj - c.d * dproj) / c.sin_tilt - d_dot * (ds / c.sin_tilt);
        let (rho_dot, drho_dot) = (-d_dot * radius, -dd_dot * radius);
        let dcorrection = dw.cross(&rho_dot) + w.cross(&drho_dot)
            - dw.cross(&w.cross(&c.rho))
            - w.cross(&dw.cross(&c.rho))
            - w.cross(&w.cross(&drho));
        for (i, e) in [self.normal, self.t1, self.t2].iter().enumerate() {
            tangents.add_point_velocity_rel(i, kin, k, &c.point, &dpoint, e, 1.0);
            tangents.add_acceleration(i, e.dot(&dcorrection));
        }
        Ok(())
    }

    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        let c = self.contact(kin)?;
        // n · (O' + C) − h, with O' added last to keep the relative digits.
        out[0] = self.normal.dot(&c.point) + (self.normal.dot(&kin.stage().origin) - self.height);
        Ok(())
    }

    fn reaction(&self, kin: &Kinematics<'_>, lambda: &[f64]) -> Result<Option<Reaction>, Error> {
        let c = self.contact(kin)?;
        Ok(Some(Reaction {
            body: self.wheel,
            point: kin.stage().origin + c.point,
            force: self.normal * lambda[0] + self.t1 * lambda[1] + self.t2 * lambda[2],
            torque: Vector3::zeros(),
        }))
    }
}
