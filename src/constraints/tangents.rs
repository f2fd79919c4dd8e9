//! Exact derivatives of a constraint's rows along one tangent direction of
//! the state: what the exact linearization of a constrained system
//! ([`crate::linearize::Linearizer::jacobian`]) asks of each constraint.
//!
//! # What a constraint writes
//! For one direction `x_r` (a tangent coordinate `δq_r` of q, see
//! [`crate::derivatives`], or a speed `u_r`), at the state `(t, q, u)` and
//! the constrained accelerations `a = du/dt` with multipliers `λ`:
//!
//! ```text
//! velocity[i]     = ∂(A u + b)_i / ∂δq_r      at fixed u        (configuration directions only)
//! acceleration[i] = ∂(A a + c)_i / ∂x_r       at fixed a        (c: the acceleration bias)
//! force[s]       += Σ_i λ_i ∂A_is / ∂δq_r                        (= ∂(Aᵀ λ)/∂δq_r at fixed λ)
//! ```
//!
//! A row `scale · e · v^P` of a body point `P` of body k at `p` (relative to
//! the computation origin O', which is held fixed in these derivatives),
//! with `e` fixed in E, has, when body k moves by the twist `s` (`s = S_r`
//! if the direction `δq_r` moves k, zero otherwise) and `P` moves by `δp`
//! (`δp = s × p` for a material point; a contact point that slides over the
//! rim moves otherwise):
//!
//! ```text
//! δ(e · v^P) = e · (δV.lin + δω × p + ω × δp)
//! δ(e · a^P) = e · (δÂ.lin + δÂ.ang × p + Â.ang × δp + δω × V(p) + ω × (δV.lin + δω × p + ω × δp))
//! δA_is      = e · (δS_s(p) + S_s.ang × δp),   δS_s = s ×ᵐ S_s for the columns the motion turns
//! ```
//!
//! with `V = (ω, V.lin)` the body's twist and `Â` its spatial acceleration at
//! `a` (both as the tangent-linear pass of [`crate::derivatives`] forms them,
//! with their tangents `δV`, `δÂ`), and `a^P = Â(p) + ω × V(p)` the point's
//! acceleration, which is `A a + c` of the row.

use nalgebra::Vector3;

use crate::derivatives::TangentBuffers;
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::BodyId;
use crate::spatial::Motion;

/// Where a [`Constraint`](super::Constraint) writes the derivatives of its
/// rows along one tangent direction (see the module docs of
/// `constraints/tangents.rs` in the crate's source and
/// [`Constraint::row_tangents`](super::Constraint::row_tangents)). Entries
/// arrive zeroed; the helpers add to them.
#[derive(Debug)]
pub struct RowTangents<'a> {
    /// `Some(r)`: the tangent coordinate δq_r; `None`: a speed direction.
    pub(crate) coordinate: Option<usize>,
    /// The speed index r of the direction.
    pub(crate) r: usize,
    /// The twist `S_r` (world components about O').
    pub(crate) s_r: Motion,
    pub(crate) pass: &'a TangentBuffers,
    pub(crate) lambda: &'a [f64],
    pub(crate) velocity: &'a mut [f64],
    pub(crate) acceleration: &'a mut [f64],
    pub(crate) force: &'a mut [f64],
}

impl RowTangents<'_> {
    /// Number of rows of the constraint.
    pub fn rows(&self) -> usize {
        self.velocity.len()
    }

    /// Whether the direction is a tangent coordinate of q (else a speed).
    pub fn is_configuration(&self) -> bool {
        self.coordinate.is_some()
    }

    /// The twist by which body k moves in this direction (zero for a speed
    /// direction or a body outside the moved subtree).
    pub(crate) fn body_motion(&self, k: usize) -> Motion {
        if self.coordinate.is_some() && self.pass.in_subtree[k] {
            self.s_r
        } else {
            Motion::ZERO
        }
    }

    /// The tangent of body k's twist ω (E components).
    pub(crate) fn angular_velocity_tangent(&self, k: usize) -> Vector3<f64> {
        if self.pass.in_subtree[k] {
            self.pass.dv[k].ang
        } else {
            Vector3::zeros()
        }
    }

    /// Adds the tangents of the row `scale · dir · v^P` for the material
    /// point of `body` at `point` (body-frame components, m) and a direction
    /// `dir` fixed in E: the counterpart of
    /// [`ConstraintRows::add_point_velocity`](super::ConstraintRows::add_point_velocity).
    /// Errors: a body not in the model, a row `i` not below
    /// [`rows`](Self::rows) ([`ConstraintError::InvalidDefinition`](super::ConstraintError::InvalidDefinition)).
    pub fn add_point_velocity(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        body: BodyId,
        point: &Vector3<f64>,
        dir: &Vector3<f64>,
        scale: f64,
    ) -> Result<(), Error> {
        let k = kin.model.check_body(body)?;
        if i >= self.rows() {
            return Err(super::ConstraintError::InvalidDefinition {
                constraint: String::new(),
                reason: format!("row {i} written of a constraint with {} rows", self.rows()),
            }
            .into());
        }
        let p = kin.stage().position[k] + kin.stage().rotation[k] * point;
        let dp = self.body_motion(k).velocity_at(&p);
        self.add_point_velocity_rel(i, kin, k, &p, &dp, dir, scale);
        Ok(())
    }

    /// As [`add_point_velocity`](Self::add_point_velocity) for the point at
    /// `p` relative to O' that moves by `dp` in this direction (a material
    /// point: `body_motion(k).velocity_at(p)`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add_point_velocity_rel(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        k: usize,
        p: &Vector3<f64>,
        dp: &Vector3<f64>,
        dir: &Vector3<f64>,
        scale: f64,
    ) {
        let e = dir * scale;
        let stage = kin.stage();
        let inside = self.pass.in_subtree[k];
        let (dv, da) = if inside {
            (self.pass.dv[k], self.pass.da[k])
        } else {
            (Motion::ZERO, Motion::ZERO)
        };
        let v = stage.frame_twist[k];
        let acc = self.pass.acceleration[k];
        let w = v.ang;
        let dw = dv.ang;
        let dvp = dv.lin + dw.cross(p) + w.cross(dp);
        if self.coordinate.is_some() {
            self.velocity[i] += e.dot(&dvp);
        }
        let dap = da.lin
            + da.ang.cross(p)
            + acc.ang.cross(dp)
            + dw.cross(&v.velocity_at(p))
            + w.cross(&dvp);
        self.acceleration[i] += e.dot(&dap);
        if self.coordinate.is_none() {
            return;
        }
        // λ_i δA_is over the speeds s that move body k.
        let l = self.lambda[i];
        if l == 0.0 {
            return;
        }
        let model = kin.model;
        let j0 = model.speed_body[self.r];
        let mut at = Some(k);
        while let Some(jb) = at {
            let jd = &model.joints[jb];
            for (local, s) in (jd.u_offset..jd.u_offset + jd.nu).enumerate() {
                let col = stage.partial_twist[s];
                let turns = self.pass.in_subtree[jb]
                    && (jb != j0
                        || crate::algorithms::derivatives::fixed_in_child(&jd.joint.kind, local));
                let mut d = col.ang.cross(dp);
                if turns {
                    d += self.s_r.cross_motion(&col).velocity_at(p);
                }
                self.force[s] += l * e.dot(&d);
            }
            at = jd.parent;
        }
    }

    /// Adds the tangents of the row `scale · dir · ω^k` with a direction
    /// that changes by `ddir` in this direction (E components):
    /// `δ(dir · ω) = δdir · ω + dir · δω`, `δ(dir · ω̇) = δdir · ω̇ + dir · δω̇`
    /// (`ω̇ = Â.ang` at the constrained accelerations) and
    /// `δA_is = δdir · S_s.ang + dir · (s × S_s.ang)` for the columns the
    /// motion turns. A turning direction's own bias term `ḋir · ω` is the
    /// constraint's to differentiate.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add_angular_velocity_rel(
        &mut self,
        i: usize,
        kin: &Kinematics<'_>,
        k: usize,
        dir: &Vector3<f64>,
        ddir: &Vector3<f64>,
        scale: f64,
    ) {
        let (e, de) = (dir * scale, ddir * scale);
        let stage = kin.stage();
        let (dv, da) = (self.pass.dv[k], self.pass.da[k]);
        let w = stage.frame_twist[k].ang;
        let w_dot = self.pass.acceleration[k].ang;
        if self.coordinate.is_some() {
            self.velocity[i] += de.dot(&w) + e.dot(&dv.ang);
        }
        self.acceleration[i] += de.dot(&w_dot) + e.dot(&da.ang);
        if self.coordinate.is_none() {
            return;
        }
        let l = self.lambda[i];
        if l == 0.0 {
            return;
        }
        let model = kin.model;
        let j0 = model.speed_body[self.r];
        let mut at = Some(k);
        while let Some(jb) = at {
            let jd = &model.joints[jb];
            for (local, s) in (jd.u_offset..jd.u_offset + jd.nu).enumerate() {
                let col = stage.partial_twist[s].ang;
                let turns = self.pass.in_subtree[jb]
                    && (jb != j0
                        || crate::algorithms::derivatives::fixed_in_child(&jd.joint.kind, local));
                let mut d = de.dot(&col);
                if turns {
                    d += e.dot(&self.s_r.ang.cross(&col));
                }
                self.force[s] += l * d;
            }
            at = jd.parent;
        }
    }

    /// Adds `value` to the acceleration tangent of row `i` (a term of the
    /// bias that the point helper does not form).
    pub(crate) fn add_acceleration(&mut self, i: usize, value: f64) {
        self.acceleration[i] += value;
    }
}
