//! Velocity-product ("bias") accelerations of body points and the speeds
//! that move a body: what constraint rows are made of.
//!
//! The acceleration of a body point with du/dt = 0 is the velocity-product
//! part of its acceleration, `a^P = Σ_r v_r^P du_r/dt + a^P_0`; for a
//! velocity constraint `v^P · e = 0` with `e` fixed in E it is the
//! acceleration bias `c`. It comes from the kinematics pass's spatial bias
//! acceleration `(α_0, a_0)` (referred to O') by the classical conversion
//! `a^P_0 = a_0 + α_0 × p + ω × v^P`.

use nalgebra::Vector3;

use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::BodyId;

impl Kinematics<'_> {
    /// Acceleration in E of the body point at `point` (body-frame
    /// components, m) with du/dt = 0: the velocity-product (bias) part of its
    /// acceleration, m/s², E components (prescribed accelerations included).
    pub fn point_bias_acceleration(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(point_bias_rel(self, k, &p))
    }

    /// Angular acceleration of the body with du/dt = 0, rad/s², E components.
    pub fn angular_bias_acceleration(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.frame_bias_acceleration[k].ang)
    }

    /// Remainder `v_t^P` (from prescribed motion) of the velocity of the body
    /// point at `point` (body frame): `v^P = Σ_r v_r^P u_r + v_t^P`, m/s.
    pub fn point_velocity_remainder(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(self.buf.twist_remainder[k].velocity_at(&p))
    }

    /// Absolute position of the body point at `point` (body frame), m.
    pub fn point_position(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.origin + self.buf.position[k] + self.buf.rotation[k] * point)
    }
}

/// Bias acceleration of body k's point at `p` (relative to O').
pub(crate) fn point_bias_rel(kin: &Kinematics<'_>, k: usize, p: &Vector3<f64>) -> Vector3<f64> {
    let a0 = &kin.stage().frame_bias_acceleration[k];
    let tw = &kin.stage().frame_twist[k];
    a0.lin + a0.ang.cross(p) + tw.ang.cross(&tw.velocity_at(p))
}

/// Calls `f(r)` for every generalized speed that moves body k (its joint's
/// and its ancestors' speeds): the only nonzero partial velocities of k.
#[inline]
pub(crate) fn for_each_speed_of(kin: &Kinematics<'_>, k: usize, mut f: impl FnMut(usize)) {
    let mut at = Some(k);
    while let Some(j) = at {
        let jd = &kin.model.joints[j];
        for r in jd.u_offset..jd.u_offset + jd.nu {
            f(r);
        }
        at = jd.parent;
    }
}

/// Calls `f(j, S)` for every prescribed joint on body k's path to the ground
/// (its own included), with `j` its index among the prescribed joints (body
/// order) and `S` its unit motion vector: the partial twists of body k with
/// respect to the prescribed rates (`v_rem = Σ_j S_j dq_j/dt`).
#[inline]
pub(crate) fn for_each_prescribed_of(
    kin: &Kinematics<'_>,
    k: usize,
    mut f: impl FnMut(usize, &crate::spatial::Motion),
) {
    let prescribed = &kin.model.topology.prescribed;
    if prescribed.is_empty() {
        return;
    }
    let mut at = Some(k);
    while let Some(j) = at {
        if let Ok(index) = prescribed.binary_search(&j) {
            f(index, &kin.stage().joint_axis[j]);
        }
        at = kin.model.joints[j].parent;
    }
}
