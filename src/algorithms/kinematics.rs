//! The kinematics pass: one sweep from the root outwards (parents before
//! children) that places every body, forms its twist and the partial twist of
//! every generalized speed, and the velocity-product (bias) accelerations.
//! The public view of its results is [`crate::kinematics::Kinematics`], whose
//! module docs state the partial velocity tables it fills.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};

use crate::Model;
use crate::model::EvalError;
use crate::model::view::check_finite;
use crate::model::{Drive, JointKind, check_len};
use crate::motion::MotionSample;
use crate::spatial::{Motion, mat_mat, mat_vec, rotate_inertia};
use crate::workspace::KinematicsBuffers;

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

/// The kinematics pass (see the module docs of [`crate::kinematics`]). Fills `buf` at `(t, q, u)`.
pub(crate) fn forward_pass(
    model: &Model,
    buf: &mut KinematicsBuffers,
    t: f64,
    q: &[f64],
    u: &[f64],
) -> Result<(), EvalError> {
    check_len("q", model.nq, q.len())?;
    check_len("u", model.nu, u.len())?;
    if !t.is_finite() {
        return Err(EvalError::NonFiniteState {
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
                    return Err(EvalError::NonFiniteInput {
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
