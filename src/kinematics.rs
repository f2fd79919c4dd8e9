//! The kinematics pass: poses, velocities, partial velocity and partial
//! angular velocity tables, and the velocity-product (bias) accelerations.
//!
//! For every body `k` and generalized speed `u_r`, Kane's partial angular
//! velocity `ω_r^k = ∂ω^k/∂u_r` and partial velocity of the mass centre
//! `v_r^k = ∂v^k/∂u_r` are such that
//!
//! ```text
//! ω^k = Σ_r ω_r^k u_r + ω_t^k,     v^k = Σ_r v_r^k u_r + v_t^k,
//! ```
//!
//! where the remainders `ω_t^k`, `v_t^k` come from prescribed joint motion.
//! Internally one motion vector per speed (the joint's motion subspace in
//! world components, referred to the computation origin O') serves every body
//! the speed moves: `ω_r^k` is its angular part and `v_r^k` follows by the
//! two-point formula; bodies the speed does not move have zero entries.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};

use crate::Model;
use crate::error::Error;
use crate::model::{BodyId, Drive, JointKind, check_len};
use crate::motion::MotionSample;
use crate::spatial::{Motion, mat_mat, mat_vec, rotate_inertia};
use crate::workspace::{KinematicsBuffers, Workspace};

impl Model {
    /// Runs the kinematics pass at `(t, q, u)` and returns a view of its
    /// results: poses, velocities, the partial velocity tables.
    ///
    /// Quaternions in `q` are normalized on use. Errors: wrong lengths
    /// ([`Error::StateLength`]), non-finite entries
    /// ([`Error::NonFiniteState`]), a zero quaternion
    /// ([`Error::DegenerateQuaternion`]), a prescribed motion returning NaN
    /// ([`Error::NonFiniteInput`]), a workspace of another model.
    pub fn kinematics<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<Kinematics<'a>, Error> {
        ws.check(self)?;
        forward_pass(self, &mut ws.kin, t, q, u)?;
        Ok(Kinematics {
            model: self,
            buf: &ws.kin,
        })
    }

    /// Writes the kinematic differential equations `dq/dt = f(q, u)` into
    /// `qdot` (length [`nq`](Self::nq)): free translations `dp/dt = v`,
    /// quaternions `dq/dt = ½ q̂ ⊗ (0, ω)` with `q̂ = q/|q|` (ω in the
    /// child-side joint frame; the rates keep |q| constant and do not change
    /// when q is rescaled),
    /// revolute and prismatic coordinates `dq/dt = u`.
    pub fn qdot(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) -> Result<(), Error> {
        check_len("q", self.nq, q.len())?;
        check_len("u", self.nu, u.len())?;
        check_len("dq/dt", self.nq, qdot.len())?;
        check_finite("q", q)?;
        check_finite("u", u)?;
        for &(at, body) in &self.quaternion_offsets {
            let n = q[at..at + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
            if n <= f64::MIN_POSITIVE.sqrt() {
                return Err(Error::DegenerateQuaternion {
                    joint: self.joints[body].joint.name.clone(),
                    index: at,
                    norm: n,
                });
            }
        }
        kinematic_equations(self, q, u, qdot);
        Ok(())
    }
}

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFiniteState {
            what,
            index,
            value: v[index],
        }),
    }
}

/// `dq/dt` without checks (lengths and finiteness verified by the caller).
pub(crate) fn kinematic_equations(model: &Model, q: &[f64], u: &[f64], qdot: &mut [f64]) {
    for j in &model.joints {
        if j.nq == 0 {
            continue;
        }
        let (qo, uo) = (j.q_offset, j.u_offset);
        let quat_at = match j.joint.kind {
            JointKind::Free => {
                qdot[qo..qo + 3].copy_from_slice(&u[uo..uo + 3]);
                Some((qo + 3, uo + 3))
            }
            JointKind::Spherical => Some((qo, uo)),
            _ => {
                qdot[qo] = u[uo];
                None
            }
        };
        if let Some((qi, ui)) = quat_at {
            // The normalized quaternion: the rates then do not change when a
            // projection rescales q, so a cached derivative stays exact.
            let n = (q[qi] * q[qi]
                + q[qi + 1] * q[qi + 1]
                + q[qi + 2] * q[qi + 2]
                + q[qi + 3] * q[qi + 3])
                .sqrt();
            let (w, x, y, z) = (q[qi] / n, q[qi + 1] / n, q[qi + 2] / n, q[qi + 3] / n);
            let (p, r, s) = (u[ui], u[ui + 1], u[ui + 2]);
            // ½ q ⊗ (0, ω), written out.
            qdot[qi] = 0.5 * (-x * p - y * r - z * s);
            qdot[qi + 1] = 0.5 * (w * p + y * s - z * r);
            qdot[qi + 2] = 0.5 * (w * r + z * p - x * s);
            qdot[qi + 3] = 0.5 * (w * s + x * r - y * p);
        }
    }
}

/// `r R_i(angle)` for a rotation about the i-th coordinate axis: only the
/// other two columns of `r` mix (`e_a -> c e_a + s e_b`, `e_b -> -s e_a + c e_b`
/// with `(i, a, b)` cyclic).
fn rotate_about_coordinate_axis(r: &Matrix3<f64>, i: usize, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let (a, b) = ((i + 1) % 3, (i + 2) % 3);
    let (col_a, col_b) = (r.column(a).into_owned(), r.column(b).into_owned());
    let mut out = *r;
    out.set_column(a, &(col_a * c + col_b * s));
    out.set_column(b, &(col_b * c - col_a * s));
    out
}

/// The rotation matrix of the unit quaternion (w, x, y, z) at `q[at..at + 4]`.
fn rotation_from_unit_quaternion(q: &[f64], at: usize) -> Matrix3<f64> {
    let unit = Quaternion::new(q[at], q[at + 1], q[at + 2], q[at + 3]);
    *UnitQuaternion::new_unchecked(unit)
        .to_rotation_matrix()
        .matrix()
}

/// The kinematics pass (see the module docs). Fills `buf` at `(t, q, u)`.
pub(crate) fn forward_pass(
    model: &Model,
    buf: &mut KinematicsBuffers,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), Error> {
    check_len("q", model.nq, q.len())?;
    check_len("u", model.nu, u.len())?;
    if !t.is_finite() {
        return Err(Error::NonFiniteState {
            what: "t",
            index: 0,
            value: t,
        });
    }
    check_finite("q", q)?;
    check_finite("u", u)?;
    buf.t = t;
    buf.q.copy_from_slice(q);
    // Quaternions are normalized on use; the view reports what was used.
    model.normalize_quaternions(&mut buf.q)?;
    buf.u.copy_from_slice(u);

    for (k, j) in model.joints.iter().enumerate() {
        // Parent frame, relative to O'. The ground sits at -O'; O' is found
        // from body 0 below, so body 0 is placed in absolute terms first.
        let (r_par, p_par, tw_par, tw_rem_par, a0_par) = match j.parent {
            Some(p) => (
                buf.rotation[p],
                buf.position[p],
                buf.twist[p],
                buf.twist_remainder[p],
                buf.bias_acceleration[p],
            ),
            None => {
                let ground = if k == 0 {
                    Vector3::zeros()
                } else {
                    -buf.origin
                };
                (
                    Matrix3::identity(),
                    ground,
                    Motion::ZERO,
                    Motion::ZERO,
                    Motion::ZERO,
                )
            }
        };
        let r_j = if j.parent_rotation_is_identity {
            r_par
        } else {
            mat_mat(&r_par, &j.parent_rotation)
        };
        let mut p_j = p_par + mat_vec(&r_par, &j.parent_translation);

        // 1-DOF coordinate value and rate (prescribed or free).
        let sample = match (&j.joint.drive, j.nq) {
            (Drive::Prescribed(m), _) => {
                let s = m.sample(t);
                if !s.is_finite() {
                    return Err(Error::NonFiniteInput {
                        source_name: format!("prescribed motion of joint `{}`", j.joint.name),
                        t,
                    });
                }
                s
            }
            (Drive::Free, 1) => MotionSample {
                position: q[j.q_offset],
                velocity: u[j.u_offset],
                acceleration: 0.0,
            },
            _ => MotionSample::default(),
        };
        buf.joint_sample[k] = sample;

        // Child-side joint frame: its orientation, and the joint's own
        // displacement of its origin from the joint frame's.
        let (r_jc, joint_displacement) = match j.joint.kind {
            JointKind::Revolute { .. } => {
                let r = match j.coordinate_axis {
                    Some(i) => rotate_about_coordinate_axis(&r_j, i, sample.position),
                    None => {
                        let rot = Rotation3::from_axis_angle(
                            &Unit::new_unchecked(j.axis),
                            sample.position,
                        );
                        mat_mat(&r_j, rot.matrix())
                    }
                };
                (r, Vector3::zeros())
            }
            JointKind::Prismatic { .. } => (r_j, mat_vec(&r_j, &(j.axis * sample.position))),
            JointKind::Free => {
                let qo = j.q_offset;
                let t_j = Vector3::new(q[qo], q[qo + 1], q[qo + 2]);
                let r = rotation_from_unit_quaternion(&buf.q, qo + 3);
                (mat_mat(&r_j, &r), mat_vec(&r_j, &t_j))
            }
            JointKind::Spherical => (
                mat_mat(&r_j, &rotation_from_unit_quaternion(&buf.q, j.q_offset)),
                Vector3::zeros(),
            ),
            JointKind::Fixed => (r_j, Vector3::zeros()),
        };
        let r_k = if j.child_rotation_is_identity {
            r_jc
        } else {
            mat_mat(&r_jc, &j.child_rotation)
        };
        let child_offset = mat_vec(&r_jc, &j.child_translation);
        let (p_jc, p_k);
        if k == 0 {
            // O' := body 0's origin. Positions relative to it are formed from
            // the relative offsets alone, never as differences of absolute
            // positions, so no digit is lost however far the body is.
            buf.origin = p_j + joint_displacement + child_offset;
            p_k = Vector3::zeros();
            p_jc = -child_offset;
            p_j = p_jc - joint_displacement;
        } else {
            p_jc = p_j + joint_displacement;
            p_k = p_jc + child_offset;
        }

        // Motion subspace columns, relative twist, bias acceleration.
        let mut v_rel = Motion::ZERO;
        let mut a_local = Motion::ZERO;
        let uo = j.u_offset;
        match j.joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                let s = if let JointKind::Revolute { .. } = j.joint.kind {
                    Motion::rotation_about(mat_vec(&r_j, &j.axis), &p_j)
                } else {
                    Motion::translation(mat_vec(&r_j, &j.axis))
                };
                buf.joint_axis[k] = s;
                v_rel = s.scaled(sample.velocity);
                if j.nu == 1 {
                    buf.partial_twist[uo] = s;
                } else {
                    a_local = s.scaled(sample.acceleration);
                }
            }
            JointKind::Free => {
                for i in 0..3 {
                    buf.partial_twist[uo + i] = Motion::translation(r_j.column(i).into_owned());
                    buf.partial_twist[uo + 3 + i] =
                        Motion::rotation_about(r_jc.column(i).into_owned(), &p_jc);
                }
                // Σ S_r u_r, formed directly rather than column by column.
                let v_t = mat_vec(&r_j, &Vector3::new(u[uo], u[uo + 1], u[uo + 2]));
                let w = mat_vec(&r_jc, &Vector3::new(u[uo + 3], u[uo + 4], u[uo + 5]));
                let v_trans = Motion::translation(v_t);
                let v_rot = Motion::rotation_about(w, &p_jc);
                v_rel = v_trans + v_rot;
                // Translation directions are fixed in the parent, rotation
                // axes in the child: their rates differ by this term.
                a_local = v_trans.cross_motion(&v_rot);
            }
            JointKind::Spherical => {
                for i in 0..3 {
                    let s_a = Motion::rotation_about(r_jc.column(i).into_owned(), &p_jc);
                    buf.partial_twist[uo + i] = s_a;
                    v_rel += s_a.scaled(u[uo + i]);
                }
            }
            JointKind::Fixed => {}
        }
        let body = &model.bodies[k];
        buf.rotation[k] = r_k;
        buf.position[k] = p_k;
        buf.com[k] = p_k + mat_vec(&r_k, body.center_of_mass());
        buf.inertia_world[k] = rotate_inertia(&r_k, body.inertia());
        buf.twist[k] = tw_par + v_rel;
        buf.twist_remainder[k] = if j.joint.is_prescribed() {
            tw_rem_par + v_rel
        } else {
            tw_rem_par
        };
        // d/dt (S q̇) = S q̈ + Ṡ q̇ with Ṡ q̇ = v_parent ×ᵐ (S q̇) (+ a_local).
        buf.bias_acceleration[k] = a0_par + tw_par.cross_motion(&v_rel) + a_local;
    }
    Ok(())
}

/// A read-only view of the kinematics at one state, returned by
/// [`Model::kinematics`]. All vectors are in inertial (E) components; positions
/// are absolute unless a method says otherwise.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<'a> {
    pub(crate) model: &'a Model,
    pub(crate) buf: &'a KinematicsBuffers,
}

impl<'a> Kinematics<'a> {
    /// The model.
    pub fn model(&self) -> &'a Model {
        self.model
    }

    /// Time of the state, s.
    pub fn time(&self) -> f64 {
        self.buf.t
    }

    /// The coordinates as used (quaternions normalized).
    pub fn q(&self) -> &'a [f64] {
        &self.buf.q
    }

    /// The generalized speeds.
    pub fn u(&self) -> &'a [f64] {
        &self.buf.u
    }

    /// The computation origin O' (absolute position of body 0's frame origin),
    /// the point every internal position is measured from.
    pub fn computation_origin(&self) -> Vector3<f64> {
        self.buf.origin
    }

    /// Orientation of the body frame: maps body components to E components.
    pub fn rotation(&self, body: BodyId) -> Result<Rotation3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(Rotation3::from_matrix_unchecked(self.buf.rotation[k]))
    }

    /// Orientation of the body frame as a unit quaternion (w, x, y, z),
    /// converted from the rotation matrix: its sign is not continuous along
    /// a trajectory (for a free or spherical joint the state's own quaternion
    /// is in [`q`](Self::q)).
    pub fn orientation(&self, body: BodyId) -> Result<UnitQuaternion<f64>, Error> {
        Ok(UnitQuaternion::from_rotation_matrix(&self.rotation(body)?))
    }

    /// Absolute position of the body frame origin, m.
    pub fn origin(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.origin + self.buf.position[k])
    }

    /// Absolute position of the body's mass centre, m.
    pub fn center_of_mass(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.origin + self.buf.com[k])
    }

    /// Position of the body's mass centre relative to the computation origin
    /// O' (exact to round-off of the relative geometry, whatever the distance
    /// of the system from the inertial origin).
    pub fn center_of_mass_relative(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.com[k])
    }

    /// Angular velocity of the body in E, E components, rad/s.
    pub fn angular_velocity(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist[k].ang)
    }

    /// Velocity of the body's mass centre in E, m/s.
    pub fn velocity(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist[k].velocity_at(&self.buf.com[k]))
    }

    /// Velocity in E of the body point at `point` (body-frame components, m).
    pub fn point_velocity(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
    ) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(self.buf.twist[k].velocity_at(&p))
    }

    /// Partial angular velocity `ω_r^k = ∂ω^k/∂u_r` of body `k` (E components).
    #[doc(alias = "partial_angular_velocities")]
    pub fn partial_angular_velocity(&self, body: BodyId, r: usize) -> Result<Vector3<f64>, Error> {
        Ok(self.partial_twist(body, r)?.ang)
    }

    /// Partial velocity `v_r^k = ∂v^k/∂u_r` of body `k`'s mass centre (E
    /// components).
    #[doc(alias = "partial_velocities")]
    pub fn partial_velocity(&self, body: BodyId, r: usize) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.partial_twist(body, r)?.velocity_at(&self.buf.com[k]))
    }

    /// Partial velocity of the body point at `point` (body-frame components).
    pub fn partial_velocity_of_point(
        &self,
        body: BodyId,
        point: &Vector3<f64>,
        r: usize,
    ) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        let p = self.buf.position[k] + self.buf.rotation[k] * point;
        Ok(self.partial_twist(body, r)?.velocity_at(&p))
    }

    /// Remainder `ω_t^k` of the angular velocity (from prescribed motion):
    /// `ω^k = Σ_r ω_r^k u_r + ω_t^k`.
    pub fn angular_velocity_remainder(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist_remainder[k].ang)
    }

    /// Remainder `v_t^k` of the mass-centre velocity (from prescribed motion):
    /// `v^k = Σ_r v_r^k u_r + v_t^k`.
    pub fn velocity_remainder(&self, body: BodyId) -> Result<Vector3<f64>, Error> {
        let k = self.model.check_body(body)?;
        Ok(self.buf.twist_remainder[k].velocity_at(&self.buf.com[k]))
    }

    /// Value, rate and (for prescribed joints) second derivative of body
    /// `k`'s joint coordinate; `None` for joints that are not 1-DOF.
    pub fn joint_coordinate(&self, body: BodyId) -> Result<Option<MotionSample>, Error> {
        let k = self.model.check_body(body)?;
        Ok(match self.model.joints[k].joint.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                Some(self.buf.joint_sample[k])
            }
            _ => None,
        })
    }

    fn partial_twist(&self, body: BodyId, r: usize) -> Result<Motion, Error> {
        let k = self.model.check_body(body)?;
        self.model.check_speed(r)?;
        Ok(if self.model.supports(self.model.speed_body[r], k) {
            self.buf.partial_twist[r]
        } else {
            Motion::ZERO
        })
    }
}
