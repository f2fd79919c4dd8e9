//! Loop closures: a point of one body kept at a point of another (a ball
//! joint closing a loop), and the hinge variant that also keeps two axes
//! aligned.
//!
//! Ball closure, body points `P_a` (on `a`) and `P_b` (on `b` or the ground):
//!
//! ```text
//! f = e_i · (p_a − p_b) = 0,    A_ir = e_i · (v_r^Pa − v_r^Pb),    c_i = e_i · (a_0^Pa − a_0^Pb)
//! ```
//!
//! for the E-fixed directions `e_i` (all three axes, or the two in a plane
//! with [`BallClosure::in_plane`] for planar linkages, where the third row
//! would be redundant). The multipliers are the components of the force the
//! closure exerts on `a` at `P_a` (and minus it on `b`).
//!
//! Hinge closure: the ball rows plus the alignment of `a`'s axis `α` with
//! `b`'s axis, written with two unit vectors `β`, `γ` fixed in `b` and
//! perpendicular to its axis:
//!
//! ```text
//! f = (α · β, α · γ) = 0,    df/dt = (ω_a − ω_b) · (α × β),  ...
//! c = (α_0a − α_0b) · (α × β) + ((ω_a × α) × β + α × (ω_b × β)) · (ω_a − ω_b)
//! ```
//!
//! whose multipliers are the components of the constraint torque on `a`
//! along `α × β` and `α × γ`.

use nalgebra::Vector3;

use super::reactions::Reaction;
use super::{Constraint, ConstraintError, ConstraintRows, RowTangents};
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::{BodyId, Model};

/// The other end of a closure: a body point, or a point fixed in E.
#[derive(Debug, Clone, Copy, PartialEq)]
enum End {
    Body(BodyId, Vector3<f64>),
    Ground(Vector3<f64>),
}

impl End {
    /// Position relative to O'.
    fn position_rel(&self, kin: &Kinematics<'_>) -> Vector3<f64> {
        match self {
            End::Body(b, p) => kin.stage().position[b.index] + kin.stage().rotation[b.index] * p,
            End::Ground(p) => p - kin.stage().origin,
        }
    }
}

/// A ball-joint loop closure: the body point `point_a` of `body_a` coincides
/// with the body point `point_b` of `body_b` (or with a point fixed in E).
/// 3 holonomic rows (2 with [`in_plane`](Self::in_plane)).
#[derive(Debug, Clone, PartialEq)]
pub struct BallClosure {
    name: String,
    body_a: BodyId,
    point_a: Vector3<f64>,
    other: End,
    /// Row directions, E components (orthonormal).
    dirs: [Vector3<f64>; 3],
    rows: usize,
}

/// Two unit vectors completing `n` (unit) to a right-handed orthonormal basis.
pub(crate) fn perpendiculars(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    // The coordinate axis least aligned with n gives a well-conditioned cross product.
    let i = n.iamin();
    let e = Vector3::ith(i, 1.0);
    let b = n.cross(&e).normalize();
    (b, n.cross(&b))
}

fn unit(name: &str, what: &str, v: &Vector3<f64>) -> Result<Vector3<f64>, ConstraintError> {
    let n = v.norm();
    if !(n.is_finite() && n > 1e-12) {
        return Err(ConstraintError::InvalidDefinition {
            constraint: name.to_owned(),
            reason: format!("{what} {v:?} must be finite and non-zero"),
        });
    }
    Ok(v / n)
}

fn check_body(name: &str, model: &Model, b: BodyId) -> Result<(), ConstraintError> {
    model
        .check_body(b)
        .map(|_| ())
        .map_err(|e| ConstraintError::InvalidDefinition {
            constraint: name.to_owned(),
            // The model layer's message: a foreign id names both models.
            reason: e.to_string(),
        })
}

fn check_finite(name: &str, what: &str, v: &Vector3<f64>) -> Result<(), ConstraintError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ConstraintError::InvalidDefinition {
            constraint: name.to_owned(),
            reason: format!("{what} {v:?} must be finite"),
        })
    }
}

impl BallClosure {
    /// The point `point_a` (body frame of `body_a`, m) kept at `point_b`
    /// (body frame of `body_b`, m).
    pub fn new(
        name: impl Into<String>,
        body_a: BodyId,
        point_a: Vector3<f64>,
        body_b: BodyId,
        point_b: Vector3<f64>,
    ) -> BallClosure {
        BallClosure {
            name: name.into(),
            body_a,
            point_a,
            other: End::Body(body_b, point_b),
            dirs: [Vector3::x(), Vector3::y(), Vector3::z()],
            rows: 3,
        }
    }

    /// The point `point_a` (body frame of `body_a`) kept at the point
    /// `ground_point` fixed in E (absolute, m).
    pub fn to_ground(
        name: impl Into<String>,
        body_a: BodyId,
        point_a: Vector3<f64>,
        ground_point: Vector3<f64>,
    ) -> BallClosure {
        BallClosure {
            other: End::Ground(ground_point),
            ..BallClosure::new(name, body_a, point_a, body_a, Vector3::zeros())
        }
    }

    /// Keeps only the two rows perpendicular to `normal` (E components): the
    /// closure of a planar linkage moving in the plane normal to `normal`,
    /// whose out-of-plane row is identically satisfied (and would be
    /// reported as [`ConstraintError::Redundant`]). A normal whose norm is
    /// not above 1e-12 (or not finite) is refused by
    /// [`ConstraintSet::new`](super::ConstraintSet::new).
    pub fn in_plane(mut self, normal: Vector3<f64>) -> BallClosure {
        let n = normal.norm();
        if n.is_finite() && n > 1e-12 {
            let (e1, e2) = perpendiculars(&(normal / n));
            self.dirs = [e1, e2, normal / n];
            self.rows = 2;
        } else {
            self.dirs = [Vector3::zeros(); 3];
            self.rows = 2;
        }
        self
    }

    /// The row directions (E components), one per row.
    pub fn directions(&self) -> &[Vector3<f64>] {
        &self.dirs[..self.rows]
    }
}

impl Constraint for BallClosure {
    fn name(&self) -> &str {
        &self.name
    }

    fn rows(&self) -> usize {
        self.rows
    }

    fn holonomic_rows(&self) -> usize {
        self.rows
    }

    fn check(&self, model: &Model) -> Result<(), ConstraintError> {
        check_body(&self.name, model, self.body_a)?;
        check_finite(&self.name, "point_a", &self.point_a)?;
        match self.other {
            End::Body(b, p) => {
                check_body(&self.name, model, b)?;
                check_finite(&self.name, "point_b", &p)?;
                if b == self.body_a {
                    return Err(ConstraintError::InvalidDefinition {
                        constraint: self.name.clone(),
                        reason: "a closure needs two different bodies".into(),
                    });
                }
            }
            End::Ground(p) => check_finite(&self.name, "ground point", &p)?,
        }
        if self.dirs[0] == Vector3::zeros() {
            return Err(ConstraintError::InvalidDefinition {
                constraint: self.name.clone(),
                reason: "the plane normal must be finite and non-zero".into(),
            });
        }
        Ok(())
    }

    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        let ka = self.body_a.index;
        let pa = kin.stage().position[ka] + kin.stage().rotation[ka] * self.point_a;
        for (i, e) in self.dirs[..self.rows].iter().enumerate() {
            rows.add_point_velocity_rel(i, kin, ka, &pa, e, 1.0);
            if let End::Body(b, p) = self.other {
                let pb = kin.stage().position[b.index] + kin.stage().rotation[b.index] * p;
                rows.add_point_velocity_rel(i, kin, b.index, &pb, e, -1.0);
            }
        }
        Ok(())
    }

    fn row_tangents(
        &self,
        kin: &Kinematics<'_>,
        tangents: &mut RowTangents<'_>,
    ) -> Result<(), Error> {
        // Material points, directions fixed in E: the point helper is exact.
        let ka = self.body_a.index;
        let pa = kin.stage().position[ka] + kin.stage().rotation[ka] * self.point_a;
        let dpa = tangents.body_motion(ka).velocity_at(&pa);
        for (i, e) in self.dirs[..self.rows].iter().enumerate() {
            tangents.add_point_velocity_rel(i, kin, ka, &pa, &dpa, e, 1.0);
            if let End::Body(b, p) = self.other {
                let kb = b.index;
                let pb = kin.stage().position[kb] + kin.stage().rotation[kb] * p;
                let dpb = tangents.body_motion(kb).velocity_at(&pb);
                tangents.add_point_velocity_rel(i, kin, kb, &pb, &dpb, e, -1.0);
            }
        }
        Ok(())
    }

    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        let ka = self.body_a.index;
        let d = kin.stage().position[ka] + kin.stage().rotation[ka] * self.point_a
            - self.other.position_rel(kin);
        for (o, e) in out.iter_mut().zip(&self.dirs[..self.rows]) {
            *o = e.dot(&d);
        }
        Ok(())
    }

    fn reaction(&self, kin: &Kinematics<'_>, lambda: &[f64]) -> Result<Option<Reaction>, Error> {
        let force = self.dirs[..self.rows]
            .iter()
            .zip(lambda)
            .fold(Vector3::zeros(), |f, (e, l)| f + e * *l);
        Ok(Some(Reaction {
            body: self.body_a,
            point: kin.point_position(self.body_a, &self.point_a)?,
            force,
            torque: Vector3::zeros(),
        }))
    }
}

/// A hinge loop closure: the ball closure of `point_a` (on `body_a`) and
/// `point_b` (on `body_b`, or fixed in E) plus the alignment of the unit axis
/// `axis_a` (body frame of `a`) with `axis_b` (body frame of `b`, or E).
/// 5 holonomic rows: three for the point, two for the axis.
#[derive(Debug, Clone, PartialEq)]
pub struct HingeClosure {
    ball: BallClosure,
    axis_a: Vector3<f64>,
    /// Unit vectors perpendicular to b's axis (b's body frame, or E).
    beta: Vector3<f64>,
    gamma: Vector3<f64>,
    /// Axes as given, for `check`.
    raw: (Vector3<f64>, Vector3<f64>),
}

impl HingeClosure {
    /// A hinge between `body_a` and `body_b`: the points coincide and the
    /// axes (each in its own body frame) stay aligned. The axes need not be
    /// unit; one whose norm is not above 1e-12 (or not finite) is refused by
    /// [`ConstraintSet::new`](super::ConstraintSet::new).
    pub fn new(
        name: impl Into<String>,
        body_a: BodyId,
        point_a: Vector3<f64>,
        axis_a: Vector3<f64>,
        body_b: BodyId,
        point_b: Vector3<f64>,
        axis_b: Vector3<f64>,
    ) -> HingeClosure {
        let ball = BallClosure::new(name, body_a, point_a, body_b, point_b);
        HingeClosure::from_ball(ball, axis_a, axis_b)
    }

    /// A hinge between `body_a` and the ground: `point_a` stays at
    /// `ground_point` and `axis_a` along `ground_axis` (both E).
    pub fn to_ground(
        name: impl Into<String>,
        body_a: BodyId,
        point_a: Vector3<f64>,
        axis_a: Vector3<f64>,
        ground_point: Vector3<f64>,
        ground_axis: Vector3<f64>,
    ) -> HingeClosure {
        let ball = BallClosure::to_ground(name, body_a, point_a, ground_point);
        HingeClosure::from_ball(ball, axis_a, ground_axis)
    }

    fn from_ball(ball: BallClosure, axis_a: Vector3<f64>, axis_b: Vector3<f64>) -> HingeClosure {
        let unit_or_zero = |v: Vector3<f64>| {
            let n = v.norm();
            if n.is_finite() && n > 1e-12 {
                v / n
            } else {
                Vector3::zeros()
            }
        };
        let (a, b) = (unit_or_zero(axis_a), unit_or_zero(axis_b));
        let (beta, gamma) = if b == Vector3::zeros() {
            (b, b)
        } else {
            perpendiculars(&b)
        };
        HingeClosure {
            ball,
            axis_a: a,
            beta,
            gamma,
            raw: (axis_a, axis_b),
        }
    }

    /// `(α, β, γ, ω_b)` in E: a's axis, b's perpendiculars, b's angular velocity.
    fn frames(
        &self,
        kin: &Kinematics<'_>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let ka = self.ball.body_a.index;
        let alpha = kin.stage().rotation[ka] * self.axis_a;
        match self.ball.other {
            End::Body(b, _) => (
                alpha,
                kin.stage().rotation[b.index] * self.beta,
                kin.stage().rotation[b.index] * self.gamma,
                kin.stage().twist[b.index].ang,
            ),
            End::Ground(_) => (alpha, self.beta, self.gamma, Vector3::zeros()),
        }
    }
}

impl Constraint for HingeClosure {
    fn name(&self) -> &str {
        &self.ball.name
    }

    fn rows(&self) -> usize {
        5
    }

    fn holonomic_rows(&self) -> usize {
        5
    }

    fn check(&self, model: &Model) -> Result<(), ConstraintError> {
        self.ball.check(model)?;
        unit(&self.ball.name, "axis_a", &self.raw.0)?;
        unit(&self.ball.name, "axis_b", &self.raw.1)?;
        Ok(())
    }

    fn velocity_rows(
        &self,
        kin: &Kinematics<'_>,
        rows: &mut ConstraintRows<'_>,
    ) -> Result<(), Error> {
        self.ball.velocity_rows(kin, rows)?;
        let ka = self.ball.body_a.index;
        let (alpha, beta, gamma, w_b) = self.frames(kin);
        let w_a = kin.stage().twist[ka].ang;
        let w_rel = w_a - w_b;
        for (i, perp) in [(3, beta), (4, gamma)] {
            let dir = alpha.cross(&perp);
            rows.add_angular_velocity(i, kin, self.ball.body_a, &dir, 1.0)?;
            if let End::Body(b, _) = self.ball.other {
                rows.add_angular_velocity(i, kin, b, &dir, -1.0)?;
            }
            // The direction turns with both bodies.
            let dir_rate = w_a.cross(&alpha).cross(&perp) + alpha.cross(&w_b.cross(&perp));
            *rows.bias_mut(i) += dir_rate.dot(&w_rel);
        }
        Ok(())
    }

    fn row_tangents(
        &self,
        kin: &Kinematics<'_>,
        tangents: &mut RowTangents<'_>,
    ) -> Result<(), Error> {
        self.ball.row_tangents(kin, tangents)?;
        let ka = self.ball.body_a.index;
        let (alpha, beta, gamma, w_b) = self.frames(kin);
        let w_a = kin.stage().twist[ka].ang;
        // α turns with a, β and γ with b (fixed in E for the ground).
        let d_alpha = tangents.body_motion(ka).ang.cross(&alpha);
        let (theta_b, dw_b, kb) = match self.ball.other {
            End::Body(b, _) => (
                tangents.body_motion(b.index).ang,
                tangents.angular_velocity_tangent(b.index),
                Some(b.index),
            ),
            End::Ground(_) => (Vector3::zeros(), Vector3::zeros(), None),
        };
        let dw_a = tangents.angular_velocity_tangent(ka);
        let (w_rel, dw_rel) = (w_a - w_b, dw_a - dw_b);
        for (i, perp) in [(3, beta), (4, gamma)] {
            let d_perp = theta_b.cross(&perp);
            let dir = alpha.cross(&perp);
            let d_dir = d_alpha.cross(&perp) + alpha.cross(&d_perp);
            tangents.add_angular_velocity_rel(i, kin, ka, &dir, &d_dir, 1.0);
            if let Some(kb) = kb {
                tangents.add_angular_velocity_rel(i, kin, kb, &dir, &d_dir, -1.0);
            }
            // The bias term ḋir · ω_rel of velocity_rows, differentiated.
            let dir_rate = w_a.cross(&alpha).cross(&perp) + alpha.cross(&w_b.cross(&perp));
            let d_dir_rate = (dw_a.cross(&alpha) + w_a.cross(&d_alpha)).cross(&perp)
                + w_a.cross(&alpha).cross(&d_perp)
                + d_alpha.cross(&w_b.cross(&perp))
                + alpha.cross(&(dw_b.cross(&perp) + w_b.cross(&d_perp)));
            tangents.add_acceleration(i, d_dir_rate.dot(&w_rel) + dir_rate.dot(&dw_rel));
        }
        Ok(())
    }

    fn position_error(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), Error> {
        self.ball.position_error(kin, &mut out[..3])?;
        let (alpha, beta, gamma, _) = self.frames(kin);
        out[3] = alpha.dot(&beta);
        out[4] = alpha.dot(&gamma);
        Ok(())
    }

    fn reaction(&self, kin: &Kinematics<'_>, lambda: &[f64]) -> Result<Option<Reaction>, Error> {
        let mut r = match self.ball.reaction(kin, &lambda[..3])? {
            Some(r) => r,
            None => return Ok(None),
        };
        let (alpha, beta, gamma, _) = self.frames(kin);
        r.torque = alpha.cross(&beta) * lambda[3] + alpha.cross(&gamma) * lambda[4];
        Ok(Some(r))
    }
}
