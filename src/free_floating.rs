//! The generalized Jacobian of a free-floating manipulator (Umetani and
//! Yoshida, 1989).
//!
//! A free-floating system has one free joint from the ground to its base
//! (speeds `u_b`: the base velocity and angular velocity) and 1-DOF joints
//! (revolute or prismatic; fixed joints are allowed) for the rest. Its arm
//! joint rates `θ̇` are either generalized speeds (a free coordinate in `u`)
//! or prescribed functions of time (then they are not in `u`: their motion
//! enters the kinematics through the remainders `v_t`, `ω_t`). This module
//! treats both alike: `θ̇` lists every 1-DOF joint in body order, with the
//! speed `u_r` of a free joint or the rate of a prescribed one
//! ([`FreeFloating::joint_rates`]).
//!
//! # The equations
//! Every column `c` of `(u_b, θ̇)` moves the bodies of its joint's subtree
//! with one screw `s_c = (ω_c, v_c)` (E components, referred to the
//! computation origin `O'`): for the speeds these are the partial angular
//! velocities and partial velocities of the kinematics, for a prescribed
//! joint its unit screw (axis through the joint point, or the translation
//! direction). The twist of a point `p` on body `k` and of the body is
//!
//! ```text
//! (v_p, ω_k) = J_b u_b + J_θ θ̇,        J_c = (v_c + ω_c × p, ω_c) if c moves k, else 0
//! ```
//!
//! and the system's momentum, linear `P` and angular about the system centre
//! of mass `C` (E components, as [`Kinematics::linear_momentum`] and
//! [`Kinematics::angular_momentum_about_center_of_mass`]), is linear in the
//! same rates (the momentum map):
//!
//! ```text
//! h = (P, L_C) = A_b u_b + A_θ θ̇,
//! A_c = Σ_{k moved by c} ( m_k v_c^k ,  m_k (r_k − r_C) × v_c^k + I_k ω_c ).
//! ```
//!
//! Eliminating the base speeds, `u_b = A_b⁻¹ (h − A_θ θ̇)`, gives
//!
//! ```text
//! (v_p, ω_k) = J* θ̇ + J_h h,      J* = J_θ − J_b A_b⁻¹ A_θ,      J_h = J_b A_b⁻¹.
//! ```
//!
//! `J*` (6 x n, n joints) is Umetani and Yoshida's generalized Jacobian: with
//! zero momentum (a robot released at rest) the point's velocity and the
//! body's angular velocity are `J* θ̇`; `J_h h` (6 x 6 times the momentum) is
//! the offset of a system with non-zero momentum. Both hold exactly at every
//! instant, whatever the forces, because they only restate the kinematics
//! and the definition of the momentum. Without external forces (or with
//! internal ones only) `h` is constant, so `J_h h` depends on the
//! configuration alone.
//!
//! Cost: O(n_bodies x n_columns) per evaluation; [`GeneralizedJacobian`]
//! holds the buffers, so re-evaluating allocates nothing.
//!
//! Reference: Y. Umetani and K. Yoshida, "Resolved motion rate control of
//! space manipulators with generalized Jacobian matrix", IEEE Transactions on
//! Robotics and Automation 5(3), 303–314, 1989.
//!
//! ```
//! use kane::free_floating::{FreeFloating, GeneralizedJacobian};
//! use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
//! use kane::Workspace;
//! use nalgebra::{Vector3, Vector6};
//! let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
//! let model = robot.model();
//! let ff = FreeFloating::new(model)?;
//! let mut jac = GeneralizedJacobian::new(&ff);
//! let s = Scenario::seed();
//! let mut ws = Workspace::new(model);
//! let kin = model.kinematics(&mut ws, 2.0, &s.initial_q(), &s.initial_u())?;
//! let tip = Vector3::new(-1.0, 0.0, 0.0); // the yellow arm's free end, arm frame
//! ff.evaluate(&kin, robot.yellow_arm(), &tip, &mut jac)?;
//! let mut rates = [0.0; 2];
//! ff.joint_rates(&kin, &mut rates)?;
//! let p = kin.linear_momentum();
//! let l = kin.angular_momentum_about_center_of_mass();
//! let h = Vector6::new(p.x, p.y, p.z, l.x, l.y, l.z);
//! let twist = jac.twist(&rates, &h)?;
//! let v = kin.point_velocity(robot.yellow_arm(), &tip)?;
//! assert!((Vector3::new(twist[0], twist[1], twist[2]) - v).norm() < 1e-12 * v.norm());
//! # Ok::<(), kane::Error>(())
//! ```

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::joint::OneDof;
use crate::model::{BodyId, Drive, JointKind, Model};

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), EvalError> {
    if expected == found {
        Ok(())
    } else {
        Err(EvalError::StateLength {
            what,
            expected,
            found,
        })
    }
}

/// Where an arm joint's rate comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointRate {
    /// A free coordinate: the rate is the generalized speed `u[r]`.
    Speed(usize),
    /// A prescribed coordinate: the rate is its motion's derivative.
    Prescribed,
}

/// One arm joint (a column of `J*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArmJoint {
    /// The body whose joint it is.
    pub body: BodyId,
    /// Where its rate comes from.
    pub rate: JointRate,
}

/// The structure of a free-floating system: its base and its arm joints.
/// Build it once per model with [`FreeFloating::new`].
#[derive(Debug, Clone)]
pub struct FreeFloating {
    base: BodyId,
    base_speeds: std::ops::Range<usize>,
    joints: Vec<ArmJoint>,
    /// Parent of every body (`None` for the base): which columns move a body.
    parents: Vec<Option<usize>>,
    num_bodies: usize,
    nu: usize,
}

fn structure_error(model: &Model, k: usize, reason: &'static str) -> EvalError {
    EvalError::InvalidParameter {
        context: format!(
            "free-floating system, joint `{}`",
            model
                .joint(model.body_id_of(k))
                .map(|j| j.name())
                .unwrap_or("?")
        ),
        name: "joint kind",
        value: k as f64,
        reason,
    }
}

impl FreeFloating {
    /// Checks that `model` is free-floating: exactly one joint to the ground,
    /// free, and only revolute, prismatic or fixed joints otherwise. Errors
    /// ([`EvalError::InvalidParameter`]) name the offending joint.
    pub fn new(model: &Model) -> Result<FreeFloating, EvalError> {
        let mut base = None;
        let mut joints = Vec::new();
        let mut parents = Vec::with_capacity(model.num_bodies());
        for id in model.body_ids() {
            let k = id.index();
            let joint = model.joint(id)?;
            let parent = model.parent(id)?;
            parents.push(parent.map(BodyId::index));
            match (parent, joint.kind()) {
                (None, JointKind::Free) => {
                    if base.is_some() {
                        return Err(structure_error(
                            model,
                            k,
                            "a free-floating system has exactly one joint to the ground",
                        ));
                    }
                    base = Some(id);
                }
                (None, _) => {
                    return Err(structure_error(
                        model,
                        k,
                        "the joint to the ground must be free",
                    ));
                }
                (Some(_), kind) if kind.one_dof().is_some() => {
                    let rate = match joint.drive() {
                        Drive::Free => JointRate::Speed(model.u_range(id)?.start),
                        Drive::Prescribed(_) => JointRate::Prescribed,
                    };
                    joints.push(ArmJoint { body: id, rate });
                }
                (Some(_), JointKind::Fixed) => {}
                (Some(_), _) => {
                    return Err(structure_error(
                        model,
                        k,
                        "arm joints must be revolute, prismatic or fixed",
                    ));
                }
            }
        }
        // A built model has a first body, and its joint goes to the ground:
        // with none free, the loop has refused the model already.
        let base = base.ok_or_else(|| EvalError::InvalidParameter {
            context: "free-floating system".into(),
            name: "bodies",
            value: 0.0,
            reason: "a free-floating system needs a free joint to the ground",
        })?;
        Ok(FreeFloating {
            base,
            base_speeds: model.u_range(base)?,
            joints,
            parents,
            num_bodies: model.num_bodies(),
            nu: model.nu(),
        })
    }

    /// The base (the body with the free joint).
    pub fn base(&self) -> BodyId {
        self.base
    }

    /// The arm joints, in body order: the columns of `J*` and the entries of
    /// `θ̇`.
    pub fn joints(&self) -> &[ArmJoint] {
        &self.joints
    }

    /// Writes `θ̇` at the state of `kin` into `out` (length
    /// `joints().len()`): `u[r]` for free joints, the prescribed rate for
    /// prescribed ones (rad/s or m/s).
    pub fn joint_rates(&self, kin: &Kinematics<'_>, out: &mut [f64]) -> Result<(), EvalError> {
        self.check_model(kin.model())?;
        check_len("joint rates", self.joints.len(), out.len())?;
        for (slot, j) in out.iter_mut().zip(&self.joints) {
            *slot = match j.rate {
                JointRate::Speed(r) => kin.u()[r],
                JointRate::Prescribed => kin.joint_coordinate(j.body)?.map_or(0.0, |s| s.velocity),
            };
        }
        Ok(())
    }

    fn check_model(&self, model: &Model) -> Result<(), EvalError> {
        if model.num_bodies() != self.num_bodies || model.nu() != self.nu {
            return Err(EvalError::WorkspaceMismatch {
                ws_bodies: self.num_bodies,
                ws_nu: self.nu,
                bodies: model.num_bodies(),
                nu: model.nu(),
            });
        }
        Ok(())
    }

    /// True if body `a` is `k` or one of its ancestors.
    fn supports(&self, a: usize, k: usize) -> bool {
        let mut b = Some(k);
        while let Some(i) = b {
            if i == a {
                return true;
            }
            if i < a {
                return false; // parents have smaller indices
            }
            b = self.parents[i];
        }
        false
    }

    /// Computes `J*` and `J_h` of the point `point` (body-frame components,
    /// m) on `body` at the state of `kin` into `out`.
    ///
    /// Errors: a `kin` of a model with other dimensions
    /// ([`EvalError::WorkspaceMismatch`]), an unknown body, and
    /// [`EvalError::InvalidParameter`] if the momentum map of the base is
    /// singular (a massless system).
    pub fn evaluate(
        &self,
        kin: &Kinematics<'_>,
        body: BodyId,
        point: &Vector3<f64>,
        out: &mut GeneralizedJacobian,
    ) -> Result<(), EvalError> {
        let model = kin.model();
        self.check_model(model)?;
        let n = self.joints.len();
        if out.j_star.ncols() != n {
            return Err(EvalError::StateLength {
                what: "generalized Jacobian buffer columns",
                expected: n,
                found: out.j_star.ncols(),
            });
        }
        let k_point = body.index();
        let p = body_origin_relative(kin, body)? + kin.rotation(body)? * point;
        // System centre of mass relative to O'.
        let mut r_c = Vector3::zeros();
        for b in model.body_ids() {
            r_c += kin.center_of_mass_relative(b)? * model.body(b)?.mass();
        }
        r_c /= model.total_mass();

        // Base columns: momentum map A_b and point Jacobian J_b.
        let mut a_b = Matrix6::zeros();
        let mut j_b = Matrix6::zeros();
        for (c, r) in self.base_speeds.clone().enumerate() {
            let screw = speed_screw(kin, r)?;
            let (h, t) = self.column(kin, &screw, self.base.index(), &r_c, k_point, &p)?;
            a_b.set_column(c, &h);
            j_b.set_column(c, &t);
        }
        // Arm columns: A_θ and J_θ.
        for (c, j) in self.joints.iter().enumerate() {
            let screw = match j.rate {
                JointRate::Speed(r) => speed_screw(kin, r)?,
                JointRate::Prescribed => joint_screw(kin, j.body)?,
            };
            let (h, t) = self.column(kin, &screw, j.body.index(), &r_c, k_point, &p)?;
            out.a_theta.set_column(c, &h);
            out.j_star.set_column(c, &t);
        }
        let lu = a_b.lu();
        let inv = lu
            .try_inverse()
            .ok_or_else(|| EvalError::InvalidParameter {
                context: "free-floating system".into(),
                name: "total mass",
                value: model.total_mass(),
                reason: "the momentum map of the base speeds is singular",
            })?;
        out.momentum_map = j_b * inv;
        for c in 0..n {
            let x6 = Vector6::from_iterator(out.a_theta.column(c).iter().copied());
            let col = out.momentum_map * x6;
            for i in 0..6 {
                out.j_star[(i, c)] -= col[i];
            }
        }
        Ok(())
    }

    /// Momentum `(P, L_C)` and point twist per unit rate of the column with
    /// screw `s` owned by body `owner`.
    fn column(
        &self,
        kin: &Kinematics<'_>,
        s: &Screw,
        owner: usize,
        r_c: &Vector3<f64>,
        k_point: usize,
        p: &Vector3<f64>,
    ) -> Result<(Vector6<f64>, Vector6<f64>), EvalError> {
        let model = kin.model();
        let mut lin = Vector3::zeros();
        let mut ang = Vector3::zeros();
        for b in model.body_ids().skip(owner) {
            if !self.supports(owner, b.index()) {
                continue;
            }
            let body = model.body(b)?;
            let c = kin.center_of_mass_relative(b)?;
            let v = s.lin + s.ang.cross(&c);
            let rot = kin.rotation(b)?;
            let i_w = rot * (body.inertia() * rot.inverse_transform_vector(&s.ang));
            lin += v * body.mass();
            ang += (c - r_c).cross(&v) * body.mass() + i_w;
        }
        let h = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        let t = if self.supports(owner, k_point) {
            let v = s.lin + s.ang.cross(p);
            Vector6::new(v.x, v.y, v.z, s.ang.x, s.ang.y, s.ang.z)
        } else {
            Vector6::zeros()
        };
        Ok((h, t))
    }
}

/// A unit screw: angular part and the velocity of the point at O'.
struct Screw {
    ang: Vector3<f64>,
    lin: Vector3<f64>,
}

/// Body frame origin relative to O'.
fn body_origin_relative(kin: &Kinematics<'_>, body: BodyId) -> Result<Vector3<f64>, EvalError> {
    let com = kin.model().body(body)?.center_of_mass();
    Ok(kin.center_of_mass_relative(body)? - kin.rotation(body)? * com)
}

/// The screw of speed `r` from the partial velocity tables of the body
/// that owns it.
fn speed_screw(kin: &Kinematics<'_>, r: usize) -> Result<Screw, EvalError> {
    let owner = kin.model().speed_body(r)?;
    let ang = kin.partial_angular_velocity(owner, r)?;
    let v = kin.partial_velocity(owner, r)?;
    let c = kin.center_of_mass_relative(owner)?;
    Ok(Screw {
        ang,
        lin: v - ang.cross(&c),
    })
}

/// The unit screw of body `body`'s 1-DOF joint from the geometry: the
/// child-side joint frame is `R_jc = R_k Cᵀ` for the child placement `C`, the
/// axis `R_jc a`, the joint point `o_k − R_jc c` (a revolute joint's rotation
/// keeps its axis and its point).
fn joint_screw(kin: &Kinematics<'_>, body: BodyId) -> Result<Screw, EvalError> {
    let joint = kin.model().joint(body)?;
    let placement = joint.child_placement();
    let r_k: Matrix3<f64> = *kin.rotation(body)?.matrix();
    let r_jc = r_k * placement.rotation.to_rotation_matrix().matrix().transpose();
    let origin = body_origin_relative(kin, body)?;
    let point = origin - r_jc * placement.translation.vector;
    Ok(match joint.kind().one_dof() {
        Some(OneDof::Rotation(axis)) => {
            let a = r_jc * axis;
            Screw {
                ang: a,
                lin: point.cross(&a),
            }
        }
        Some(OneDof::Translation(axis)) => Screw {
            ang: Vector3::zeros(),
            lin: r_jc * axis,
        },
        None => Screw {
            ang: Vector3::zeros(),
            lin: Vector3::zeros(),
        },
    })
}

/// `J*` and `J_h` of one point, with the buffers to recompute them without
/// allocating. Rows 0..3 are the point's velocity, rows 3..6 the body's
/// angular velocity, E components.
#[derive(Debug, Clone)]
pub struct GeneralizedJacobian {
    j_star: DMatrix<f64>,
    momentum_map: Matrix6<f64>,
    a_theta: DMatrix<f64>,
}

impl GeneralizedJacobian {
    /// Buffers for the system `ff`.
    pub fn new(ff: &FreeFloating) -> GeneralizedJacobian {
        let n = ff.joints.len();
        GeneralizedJacobian {
            j_star: DMatrix::zeros(6, n),
            momentum_map: Matrix6::zeros(),
            a_theta: DMatrix::zeros(6, n),
        }
    }

    /// The generalized Jacobian `J*` (6 x n; m/s and rad/s per unit rate).
    pub fn j_star(&self) -> &DMatrix<f64> {
        &self.j_star
    }

    /// The momentum-dependent offset `J_h = J_b A_b⁻¹` (6 x 6): the twist
    /// per unit momentum `(P, L_C)` (kg m/s, kg m²/s, E components).
    pub fn momentum_map(&self) -> &Matrix6<f64> {
        &self.momentum_map
    }

    /// The momentum map of the arm joints `A_θ` (6 x n): momentum `(P, L_C)`
    /// per unit joint rate.
    pub fn arm_momentum_map(&self) -> &DMatrix<f64> {
        &self.a_theta
    }

    /// `(v_p, ω_k) = J* θ̇ + J_h h` for joint rates `theta_dot` and momentum
    /// `h = (P, L_C)`.
    pub fn twist(&self, theta_dot: &[f64], h: &Vector6<f64>) -> Result<Vector6<f64>, EvalError> {
        check_len("joint rates", self.j_star.ncols(), theta_dot.len())?;
        let mut t = self.momentum_map * h;
        for (c, &rate) in theta_dot.iter().enumerate() {
            for i in 0..6 {
                t[i] += self.j_star[(i, c)] * rate;
            }
        }
        Ok(t)
    }
}
