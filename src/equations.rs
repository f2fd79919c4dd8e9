//! Kane's equations: generalized active forces, generalized inertia forces,
//! the mass matrix, and the solve for du/dt.
//!
//! For a system of rigid bodies `k` with mass `m_k`, central inertia `I_k`,
//! mass-centre acceleration `a^k` and angular acceleration `α^k`, Kane's
//! equations are `F_r + F*_r = 0` for every generalized speed `u_r`, with
//!
//! ```text
//! F_r  = Σ_k ( v_r^k · R_k + ω_r^k · T_k )                 (active forces)
//! F*_r = −Σ_k ( v_r^k · m_k a^k + ω_r^k · (I_k α^k + ω^k × I_k ω^k) )
//! ```
//!
//! The accelerations are linear in du/dt, `a^k = Σ_s v_s^k du_s/dt + ...`, so
//! `F*_r = −Σ_s M_rs du_s/dt − C_r` and the equations of motion read
//! `M du/dt = F − C`, with the symmetric positive definite mass matrix
//! `M_rs = Σ_k ( m_k v_r^k · v_s^k + ω_r^k · I_k ω_s^k )`.
//!
//! The sums over bodies are organized over the tree: a speed moves exactly
//! the bodies of its joint's subtree, with the same partial twist, so each
//! `F_r`, `C_r` and `M_rs` is one inner product with a subtree total
//! (composite inertia and summed wrenches). The mass matrix costs O(n d) for
//! n bodies at depth d, and the Cholesky solve O(nu³/6).

use nalgebra::DMatrix;

use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::{BodyId, check_len};
use crate::workspace::DynamicsBuffers;

/// The generalized force of one prescribed joint's drive, an owned value
/// (it outlives the workspace borrow of the [`Dynamics`] it came from).
#[derive(Debug, Clone, PartialEq)]
pub struct DriveForce {
    /// The body whose joint is prescribed.
    pub body: BodyId,
    /// The joint's name.
    pub joint: String,
    /// The drive's torque (N m, revolute) or force (N, prismatic), net of the
    /// joint force elements on the coordinate.
    pub force: f64,
}

/// A read-only view of one evaluation of the equations of motion, returned by
/// [`Model::dynamics`](crate::Model::dynamics).
#[derive(Debug, Clone, Copy)]
pub struct Dynamics<'a> {
    pub(crate) kin: Kinematics<'a>,
    pub(crate) dynamics: &'a DynamicsBuffers,
}

impl<'a> Dynamics<'a> {
    /// The kinematics of the state (poses, velocities, partial velocities).
    pub fn kinematics(&self) -> Kinematics<'a> {
        self.kin
    }

    /// The mass matrix `M` (nu x nu, symmetric positive definite).
    pub fn mass_matrix(&self) -> &'a DMatrix<f64> {
        &self.dynamics.mass_matrix
    }

    /// The generalized accelerations du/dt.
    pub fn udot(&self) -> &'a [f64] {
        &self.dynamics.udot
    }

    /// The generalized active forces `F_r`.
    #[doc(alias = "fr")]
    pub fn generalized_active_forces(&self) -> &'a [f64] {
        &self.dynamics.active
    }

    /// The generalized inertia forces `F*_r = −(M du/dt)_r − C_r` for a given
    /// `udot` (any vector, not only the solution), written into `out`.
    #[doc(alias = "fr_star")]
    pub fn generalized_inertia_forces(
        &self,
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let nu = self.kin.model.nu;
        check_len("du/dt", nu, udot.len())?;
        check_len("out", nu, out.len())?;
        let m = &self.dynamics.mass_matrix;
        for r in 0..nu {
            let mut s = self.dynamics.bias[r];
            for c in 0..nu {
                s += m[(r, c)] * udot[c];
            }
            out[r] = -s;
        }
        Ok(())
    }

    /// Angular acceleration of body `body` at the solved du/dt, rad/s², E
    /// components.
    pub fn angular_acceleration(&self, body: BodyId) -> Result<nalgebra::Vector3<f64>, EvalError> {
        let k = self.kin.model.check_body(body)?;
        Ok(self.body_angular_acceleration(k))
    }

    /// Acceleration of body `body`'s mass centre in E at the solved du/dt, m/s².
    pub fn acceleration(&self, body: BodyId) -> Result<nalgebra::Vector3<f64>, EvalError> {
        let k = self.kin.model.check_body(body)?;
        Ok(self.com_acceleration(k))
    }

    /// Acceleration of the body point at `point` (body-frame components), m/s².
    pub fn point_acceleration(
        &self,
        body: BodyId,
        point: &nalgebra::Vector3<f64>,
    ) -> Result<nalgebra::Vector3<f64>, EvalError> {
        let k = self.kin.model.check_body(body)?;
        let p = self.kin.stage().position[k] + self.kin.stage().rotation[k] * point;
        Ok(self.point_acceleration_rel(k, &p))
    }

    pub(crate) fn body_angular_acceleration(&self, k: usize) -> nalgebra::Vector3<f64> {
        self.dynamics.acceleration[k].ang
    }

    pub(crate) fn com_acceleration(&self, k: usize) -> nalgebra::Vector3<f64> {
        self.point_acceleration_rel(k, &self.kin.stage().com[k])
    }

    /// Classical acceleration of the body-k point at `p` (relative to O'):
    /// `a_p = a.lin + α × p + ω × v_p` from the spatial acceleration `a`.
    fn point_acceleration_rel(
        &self,
        k: usize,
        p: &nalgebra::Vector3<f64>,
    ) -> nalgebra::Vector3<f64> {
        let a = &self.dynamics.acceleration[k];
        let tw = &self.kin.stage().frame_twist[k];
        a.lin + a.ang.cross(p) + tw.ang.cross(&tw.velocity_at(p))
    }

    /// Generalized force each prescribed joint's drive exerts (N m or N) at
    /// the solved motion: the inverse dynamics of the prescribed coordinate,
    /// `τ = S · Σ_subtree (I a + v ×* I v − F_ext) − τ_elements`, where
    /// `τ_elements` are the joint force elements acting on the coordinate
    /// (springs, motors), so that `d(T + V)/dt` equals the drive power.
    /// One entry per prescribed joint, in body order
    /// ([`Model::num_prescribed`](crate::Model::num_prescribed) of them).
    /// These are the tree's: for a model inside a
    /// [`ConstraintSet`](crate::constraints::ConstraintSet) (a prescribed
    /// crank in a loop), the drives also hold the loop, and
    /// [`ConstrainedDynamics::drive_forces`](crate::constraints::ConstrainedDynamics::drive_forces)
    /// gives their forces with the constraint reactions.
    /// O(n) for all of them together; allocates the result (see
    /// [`drive_forces_into`](Self::drive_forces_into) for the
    /// allocation-free form).
    ///
    /// ```
    /// use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
    /// use kane::Workspace;
    /// let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    /// let model = robot.model();
    /// let s = Scenario::seed();
    /// let drives = {
    ///     let mut ws = Workspace::new(model);
    ///     model.dynamics(&mut ws, 1.0, &s.initial_q(), &s.initial_u())?.drive_forces()
    /// }; // the workspace is gone, the values stay
    /// assert_eq!(drives.len(), model.num_prescribed());
    /// assert_eq!(model.joint(drives[0].body)?.name(), drives[0].joint);
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn drive_forces(&self) -> Vec<DriveForce> {
        let model = self.kin.model;
        model
            .topology
            .prescribed
            .iter()
            .map(|&k| DriveForce {
                body: model.body_id_of(k),
                joint: model.joints[k].joint.name.clone(),
                force: self.drive_force(k),
            })
            .collect()
    }

    /// The drive forces of [`drive_forces`](Self::drive_forces) written into
    /// `out` (length [`Model::num_prescribed`](crate::Model::num_prescribed)),
    /// one entry per prescribed joint in body order, with the same element
    /// type. Allocation-free once `out` holds the joint names (a buffer
    /// returned by an earlier [`drive_forces`](Self::drive_forces) or filled
    /// by an earlier call): each name is copied into its entry's string,
    /// reusing its capacity.
    ///
    /// ```
    /// use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
    /// use kane::Workspace;
    /// let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    /// let model = robot.model();
    /// let s = Scenario::seed();
    /// let mut ws = Workspace::new(model);
    /// let mut out = model.dynamics(&mut ws, 0.0, &s.initial_q(), &s.initial_u())?.drive_forces();
    /// // Every later step: no allocation.
    /// model.dynamics(&mut ws, 1.0, &s.initial_q(), &s.initial_u())?.drive_forces_into(&mut out)?;
    /// assert_eq!(out.len(), model.num_prescribed());
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn drive_forces_into(&self, out: &mut [DriveForce]) -> Result<(), EvalError> {
        let model = self.kin.model;
        let prescribed = &model.topology.prescribed;
        check_len("out", prescribed.len(), out.len())?;
        for (slot, &k) in out.iter_mut().zip(prescribed) {
            slot.body = model.body_id_of(k);
            slot.joint.clone_from(&model.joints[k].joint.name);
            slot.force = self.drive_force(k);
        }
        Ok(())
    }

    /// Power delivered by the prescribed-motion drives, W: `Σ_j τ_j dq_j/dt`.
    /// With only conservative force elements it equals `d(T + V)/dt`; with
    /// none, the rate of the kinetic energy.
    pub fn drive_power(&self) -> f64 {
        let model = self.kin.model;
        model
            .topology
            .prescribed
            .iter()
            .map(|&k| self.drive_force(k) * self.kin.stage().joint_sample[k].velocity)
            .sum()
    }

    /// The drive force of body `k`'s prescribed joint, O(1) from the
    /// subtree sums of the drive-forces stage (`external` holds the subtree
    /// sums of the applied wrenches after the equations stage).
    fn drive_force(&self, k: usize) -> f64 {
        let d = self.dynamics;
        let net = d.drive_wrench[k] - d.external[k];
        // Joint force elements on the coordinate share the load with the drive.
        self.kin.stage().joint_axis[k].dot(&net) - d.prescribed_joint_forces[k]
    }
}
