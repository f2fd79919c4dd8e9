//! The evaluation entry points of a [`Model`], in one place: each runs the
//! stages of [`pipeline`](super::pipeline) it needs on a [`Workspace`] and
//! returns a result or a read-only view ([`Kinematics`], [`Dynamics`]).

use nalgebra::DMatrix;

use super::centroidal::{CenterOfMassMotion, CentroidalMomentum};
use super::pipeline::check_overflow;
use super::{centroidal, derivatives, pipeline, qdot};
use crate::ForwardDynamics;
use crate::derivatives::DynamicsDerivatives;
use crate::equations::Dynamics;
use crate::inverse_dynamics::InverseDynamics;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::view::check_finite;
use crate::model::{Model, check_len};
use crate::workspace::Workspace;

impl Model {
    /// Runs the kinematics pass at `(t, q, u)` and returns a view of its
    /// results: poses, velocities, the partial velocity tables.
    ///
    /// Quaternions in `q` are normalized on use. Errors: wrong lengths
    /// ([`EvalError::StateLength`]), non-finite entries
    /// ([`EvalError::NonFiniteState`]), a zero quaternion
    /// ([`EvalError::DegenerateQuaternion`]), a prescribed motion returning NaN
    /// ([`EvalError::NonFiniteInput`]), a workspace of another model.
    pub fn kinematics<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<Kinematics<'a>, EvalError> {
        pipeline::kinematics(self, ws, t, q, u)?;
        Ok(Kinematics {
            model: self,
            buf: &ws.kin,
        })
    }

    /// Writes the kinematic differential equations `dq/dt = f(q, u)` into
    /// `qdot` (length [`nq`](Self::nq)): free translations `dp/dt = v`,
    /// quaternions `dq/dt = ½ q ⊗ (0, ω)` (ω in the child-side joint frame),
    /// revolute and prismatic coordinates `dq/dt = u`, planar joints
    /// `(ẋ, ẏ) = R(θ) (v_x, v_y)`, `θ̇ = ω` (each kind's in
    /// [`crate::model::joint`]).
    ///
    /// The quaternion rate uses `q` as given, of any non-zero norm: it is
    /// orthogonal to `q`, so it keeps `|q|` constant, and the attitude
    /// `q/|q|` (the one every evaluation uses) turns at exactly ω whatever
    /// `|q|` is. A projection that rescales `q` to unit norm rescales these
    /// rates by the same factor `1/|q|`: after a renormalization the rates
    /// change by the relative amount `|q| − 1` (see
    /// [`Model::normalize_quaternions`] for what that means for a cached
    /// derivative). Errors: wrong lengths, non-finite entries, a quaternion
    /// of (near) zero norm ([`EvalError::DegenerateQuaternion`]).
    pub fn qdot(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) -> Result<(), EvalError> {
        check_len("q", self.nq, q.len())?;
        check_len("u", self.nu, u.len())?;
        check_len("dq/dt", self.nq, qdot.len())?;
        check_finite("q", q)?;
        check_finite("u", u)?;
        for &(at, body) in &self.quaternion_offsets {
            let n = q[at..at + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
            if n <= f64::MIN_POSITIVE.sqrt() {
                return Err(EvalError::DegenerateQuaternion {
                    joint: self.joints[body].joint.name.clone(),
                    index: at,
                    norm: n,
                });
            }
        }
        qdot::kinematic_equations(self, q, u, qdot);
        Ok(())
    }

    /// Evaluates the equations of motion at `(t, q, u)` and writes the
    /// generalized accelerations du/dt into `udot` (length [`nu`](Self::nu)).
    /// This is the allocation-free hot path.
    ///
    /// It runs the method of [`Model::forward_dynamics`]: the mass matrix and
    /// its Cholesky factorization for small models, the O(n) articulated-body
    /// recursion for large ones (or the one the user set); both give the same
    /// du/dt to round-off.
    ///
    /// Errors: those of [`Model::kinematics`], a force element's error,
    /// [`EvalError::MassMatrixNotPositiveDefinite`] naming the speed (a speed
    /// without inertia of its own, on either method),
    /// [`EvalError::Overflow`] naming the speed when a finite but huge
    /// state overflows du/dt (ω = 1e300 squares to infinity in the
    /// gyroscopic terms), and [`EvalError::WorkspaceTooLarge`] if the
    /// workspace's buffers could not be allocated.
    pub fn udot(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), EvalError> {
        check_len("du/dt", self.nu, udot.len())?;
        pipeline::kinematics(self, ws, t, q, u)?;
        if self.forward_dynamics() == ForwardDynamics::ArticulatedBody {
            pipeline::articulated_body(self, ws, udot)?;
        } else {
            pipeline::equations_in_free_fall(self, ws)?;
            pipeline::solve(self, ws)?;
            udot.copy_from_slice(&ws.dynamics.udot);
        }
        check_overflow(self, udot, t)
    }

    /// The state derivative `(dq/dt, du/dt)` at `(t, q, u)`: the kinematic
    /// differential equations and Kane's dynamical equations in one call.
    pub fn state_derivative(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        qdot: &mut [f64],
        udot: &mut [f64],
    ) -> Result<(), EvalError> {
        check_len("dq/dt", self.nq, qdot.len())?;
        self.udot(ws, t, q, u, udot)?;
        qdot::kinematic_equations(self, q, u, qdot);
        Ok(())
    }

    /// The mass matrix `M(q, t)` (nu x nu, symmetric positive definite) alone,
    /// without forces or the solve. Prescribed rates do not enter M.
    ///
    /// On a model whose du/dt runs the articulated-body path, the first call
    /// allocates the nu x nu buffers ([`EvalError::WorkspaceTooLarge`] if that
    /// fails).
    /// Other errors: as [`Model::udot`].
    pub fn mass_matrix<'a>(
        &self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
    ) -> Result<&'a DMatrix<f64>, EvalError> {
        ws.check(self)?;
        ws.ensure_dense(self)?;
        // Speeds do not enter M: evaluate the kinematics at u = 0 (the du/dt
        // buffer serves as the zero vector).
        ws.dynamics.udot.iter_mut().for_each(|x| *x = 0.0);
        let zeros = std::mem::take(&mut ws.dynamics.udot);
        let result = pipeline::kinematics(self, ws, t, q, &zeros);
        ws.dynamics.udot = zeros;
        result?;
        pipeline::mass_matrix(self, ws)?;
        pipeline::symmetrize(ws);
        Ok(&ws.dynamics.mass_matrix)
    }

    /// Evaluates the equations of motion at `(t, q, u)` and returns a view of
    /// every intermediate result: the kinematics, the mass matrix, the
    /// generalized active and inertia forces, du/dt and the body accelerations.
    ///
    /// This view always runs the mass-matrix path (whatever
    /// [`Model::forward_dynamics`] says), since it reports M: on a model whose
    /// du/dt runs the articulated-body path, the first call allocates the
    /// nu x nu buffers ([`EvalError::WorkspaceTooLarge`] if that fails).
    /// Other errors: as [`Model::udot`].
    pub fn dynamics<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<Dynamics<'a>, EvalError> {
        ws.check(self)?;
        ws.ensure_dense(self)?;
        pipeline::kinematics(self, ws, t, q, u)?;
        pipeline::equations_in_free_fall(self, ws)?;
        pipeline::solve(self, ws)?;
        check_overflow(self, &ws.dynamics.udot, t)?;
        pipeline::restore_frame(self, ws);
        pipeline::symmetrize(ws);
        pipeline::accelerations(self, ws);
        pipeline::drive_forces(self, ws);
        Ok(Dynamics {
            kin: Kinematics {
                model: self,
                buf: &ws.kin,
            },
            dynamics: &ws.dynamics,
        })
    }

    /// Runs the kinematics at `(t, q, u)` and writes the centroidal momentum
    /// matrix `A_G` (`6 x nu`) into `a_g`: column r is the linear momentum
    /// and the angular momentum about the system's centre of mass G (world
    /// components, linear first) that a unit speed `u_r` gives, so that
    ///
    /// ```text
    /// h_G = [P; H_G] = A_G u + h_t,        ḣ_G = A_G du/dt + b_G,
    /// A_G[:, r] = [P_r; H_O,r − c × P_r],  (H_O,r, P_r) = I^c_{b(r)} S_r
    /// ```
    ///
    /// with `I^c_b` the composite spatial inertia of the subtree moved by
    /// speed r, `S_r` its partial twist (about the computation origin O'),
    /// `c` the centre of mass relative to O', `h_t` the prescribed joints'
    /// part and `b_G` the rate at du/dt = 0 (the equations in
    /// `algorithms/centroidal.rs`). Returns `h_G`, `h_t`, `b_G`, the mass
    /// and centre of mass ([`CentroidalMomentum`]). O(n), allocation-free;
    /// Pinocchio's `ccrba` (`Ag`) and `dccrba` (`dAg v` is `b_G` on a fixed
    /// base without prescribed joints). Writes the workspace's composite
    /// inertias.
    ///
    /// Errors: those of [`Model::kinematics`]; [`EvalError::StateLength`]
    /// unless `a_g` is `6 x nu`.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// use nalgebra::{DMatrix, Vector3};
    /// let mut b = ModelBuilder::new();
    /// let rod = Body::point_mass("bob", 2.0)?.with_center_of_mass(Vector3::x())?;
    /// b.add_body(rod, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let mut a_g = DMatrix::zeros(6, 1);
    /// let h = model.centroidal_momentum_matrix(&mut ws, 0.0, &[0.0], &[3.0], &mut a_g)?;
    /// // A point mass: momentum m ω r along +y, no angular momentum about itself.
    /// assert_eq!(a_g.column(0).as_slice(), &[0.0, 2.0, 0.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(h.momentum[1], 6.0);
    /// // Its rate at du/dt = 0: the centripetal force −m ω² r along x.
    /// assert_eq!(h.momentum_rate_bias[0], -18.0);
    /// # Ok::<(), kane::Error>(())
    /// ```
    #[doc(alias = "ccrba")]
    #[doc(alias = "dccrba")]
    pub fn centroidal_momentum_matrix(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        a_g: &mut DMatrix<f64>,
    ) -> Result<CentroidalMomentum, EvalError> {
        pipeline::kinematics(self, ws, t, q, u)?;
        centroidal::composite_inertias(self, &ws.kin, &mut ws.dynamics.composite);
        centroidal::centroidal_momentum(self, &ws.kin, &ws.dynamics.composite, a_g)
    }

    /// Runs the kinematics at `(t, q, u)` and writes the Jacobian of the
    /// system's centre of mass (`3 x nu`, world components) into `jacobian`:
    ///
    /// ```text
    /// v_G = J_G u + v_G,t,   a_G = J_G du/dt + b,
    /// J_G[:, r] = (m^c_{b(r)} v_r + ω_r × h^c_{b(r)}) / m
    /// ```
    ///
    /// with `m^c` and `h^c` the mass and first moment (about O') of the
    /// subtree speed r moves, `(ω_r, v_r)` its partial twist and `m` the
    /// total mass; the rows of `A_G` over `m`. Returns the position, the
    /// velocity, its prescribed part and the acceleration at du/dt = 0
    /// ([`CenterOfMassMotion`]). O(n), allocation-free; Pinocchio's
    /// `jacobianCenterOfMass`. Writes the workspace's composite inertias.
    ///
    /// Errors: those of [`Model::kinematics`]; [`EvalError::StateLength`]
    /// unless `jacobian` is `3 x nu`.
    ///
    /// ```
    /// use kane::{Body, Joint, ModelBuilder, Parent, Workspace};
    /// use nalgebra::{DMatrix, Vector3};
    /// let mut b = ModelBuilder::new();
    /// let hub = b.add_body(Body::sphere("hub", 1.0, 0.1)?, Parent::Ground, Joint::prismatic("slide", Vector3::x()))?;
    /// let bob = Body::point_mass("bob", 1.0)?.with_center_of_mass(Vector3::y())?;
    /// b.add_body(bob, hub, Joint::revolute("hinge", Vector3::z()))?;
    /// let model = b.build()?;
    /// let mut ws = Workspace::new(&model);
    /// let mut j = DMatrix::zeros(3, 2);
    /// let com = model.center_of_mass_jacobian(&mut ws, 0.0, &[0.0, 0.0], &[0.0, 0.0], &mut j)?;
    /// assert_eq!(com.position, Vector3::new(0.0, 0.5, 0.0));
    /// // The slide moves both masses; the hinge swings the bob (half the mass) along −x.
    /// assert_eq!(j, DMatrix::from_row_slice(3, 2, &[1.0, -0.5, 0.0, 0.0, 0.0, 0.0]));
    /// # Ok::<(), kane::Error>(())
    /// ```
    #[doc(alias = "jacobianCenterOfMass")]
    pub fn center_of_mass_jacobian(
        &self,
        ws: &mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        jacobian: &mut DMatrix<f64>,
    ) -> Result<CenterOfMassMotion, EvalError> {
        pipeline::kinematics(self, ws, t, q, u)?;
        centroidal::composite_inertias(self, &ws.kin, &mut ws.dynamics.composite);
        centroidal::center_of_mass_jacobian(self, &ws.kin, &ws.dynamics.composite, jacobian)
    }

    /// Inverse dynamics by the recursive Newton-Euler algorithm: the
    /// generalized forces `τ = M du/dt + C − F` that the joint actuators
    /// must supply at `(t, q, u)` so that the given `udot` (length
    /// [`nu`](Self::nu)) results, with every force element of the model
    /// (gravity included) acting as in [`Model::udot`], and the drive forces
    /// of the prescribed joints (moving as prescribed at `t`). O(n), no mass
    /// matrix, allocation-free. The equations, the sign and floating-base
    /// conventions are in [`crate::inverse_dynamics`].
    ///
    /// Errors: those of [`Model::kinematics`], a wrong `udot` length
    /// ([`EvalError::StateLength`]), a non-finite `udot` entry
    /// ([`EvalError::NonFiniteState`]), a force element's error, and
    /// [`EvalError::NonFiniteInput`] naming the speed or drive if finite
    /// but huge inputs overflow (a τ of ±∞ or NaN is never returned).
    ///
    /// ```
    /// use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
    /// use kane::Workspace;
    /// let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    /// let model = robot.model();
    /// let s = Scenario::seed();
    /// let (q, u) = (s.initial_q(), s.initial_u());
    /// let mut ws = Workspace::new(model);
    /// let mut udot = vec![0.0; model.nu()];
    /// model.udot(&mut ws, 1.0, &q, &u, &mut udot)?;
    /// // The base floats free: no force is needed for the forward dynamics'
    /// // du/dt, and the arm drives exert what `Dynamics::drive_forces` says.
    /// let id = model.inverse_dynamics(&mut ws, 1.0, &q, &u, &udot)?;
    /// assert!(id.generalized_forces().iter().all(|f| f.abs() < 1e-12));
    /// assert_eq!(id.drive_forces().len(), model.num_prescribed());
    /// # Ok::<(), kane::Error>(())
    /// ```
    #[doc(alias = "rnea")]
    pub fn inverse_dynamics<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &[f64],
    ) -> Result<InverseDynamics<'a>, EvalError> {
        check_len("du/dt", self.nu, udot.len())?;
        check_finite("du/dt", udot)?;
        pipeline::kinematics(self, ws, t, q, u)?;
        pipeline::inverse_dynamics(self, ws, udot)?;
        Ok(InverseDynamics {
            kin: Kinematics {
                model: self,
                buf: &ws.kin,
            },
            buf: &ws.inverse,
        })
    }

    /// The generalized gravity vector `g(q) = −F_gravity(q)`: the
    /// generalized forces that hold the configuration `q` at rest against
    /// the model's gravity elements alone (those whose
    /// [`ForceElement::is_gravity`](crate::ForceElement::is_gravity) is true:
    /// [`UniformGravity`](crate::UniformGravity),
    /// [`CentralGravity`](crate::gravity::CentralGravity)), i.e.
    /// [`Model::inverse_dynamics`] at `u = 0`, `du/dt = 0` with every
    /// prescribed joint at its position at `t` and its rate and acceleration
    /// zero, and no other force element. The drive forces of the view are
    /// the prescribed joints' holding forces. O(n), allocation-free; see
    /// [`crate::inverse_dynamics`].
    ///
    /// Errors: those of [`Model::kinematics`] for `t` and `q`, a gravity
    /// element's error, [`EvalError::NonFiniteInput`] on an overflow.
    #[doc(alias = "computeGeneralizedGravity")]
    pub fn generalized_gravity<'a>(
        &'a self,
        ws: &'a mut Workspace,
        t: f64,
        q: &[f64],
    ) -> Result<InverseDynamics<'a>, EvalError> {
        pipeline::generalized_gravity(self, ws, t, q)?;
        Ok(InverseDynamics {
            kin: Kinematics {
                model: self,
                buf: &ws.kin,
            },
            buf: &ws.inverse,
        })
    }

    /// `q ← q ⊕ δq`: moves `q` (length [`nq`](Self::nq)) along the tangent
    /// `du` (length [`nu`](Self::nu), one entry per speed): the motion at
    /// the constant speeds `du` for a unit time, joint by joint (a revolute
    /// angle or prismatic displacement adds, a free joint's translation adds
    /// and its quaternion turns by the body-frame rotation vector,
    /// `Q ← Q ⊗ exp(δθ/2)`). The chart of the derivatives with respect to q
    /// ([`crate::derivatives`]). Errors: wrong lengths, non-finite entries.
    pub fn retract(&self, q: &mut [f64], du: &[f64]) -> Result<(), EvalError> {
        check_len("q", self.nq, q.len())?;
        check_len("du", self.nu, du.len())?;
        check_finite("q", q)?;
        check_finite("du", du)?;
        for j in self.joints.iter().filter(|j| j.nq > 0) {
            j.retract(q, du);
        }
        Ok(())
    }

    /// Exact derivatives of the inverse dynamics `τ = M du/dt + C − F` at
    /// `(t, q, u)` and the given `udot` (length [`nu`](Self::nu)), into `d`:
    ///
    /// ```text
    /// ∂τ/∂δq,  ∂τ/∂u,  ∂τ/∂(du/dt) = M        (each nu x nu)
    /// ∂τ/∂t                                   (nu, at fixed q, u, du/dt)
    /// ```
    ///
    /// by the analytical derivatives of the recursive Newton-Euler pass,
    /// all columns in one sweep over the composite inertias (O(n d) for
    /// depth d; M by the composite-rigid-body algorithm), allocation-free; δq is the tangent of [`Model::retract`] (free and
    /// spherical rotations as body-frame rotation vectors). The equations
    /// and conventions are in [`crate::derivatives`]; τ itself is
    /// [`Model::inverse_dynamics`]'s. `∂τ/∂t` is one more pass along the
    /// prescribed motion (their jerks, [`PrescribedMotion::jerk`](crate::motion::PrescribedMotion::jerk)),
    /// read with [`DynamicsDerivatives::tau_wrt_t`], which names the joint
    /// or force element when it is unavailable (the call itself succeeds).
    /// The du/dt results of `d` are set to NaN. Pinocchio's
    /// `computeRNEADerivatives`.
    ///
    /// Errors: those of [`Model::inverse_dynamics`];
    /// [`EvalError::DerivativesUnavailable`] for a force element without
    /// exact derivatives; [`EvalError::WorkspaceMismatch`] if `d` belongs to
    /// another model.
    ///
    /// ```
    /// use kane::{Body, DynamicsDerivatives, Joint, ModelBuilder, Parent, UniformGravity, Workspace};
    /// use nalgebra::Vector3;
    /// let mut b = ModelBuilder::new();
    /// let bob = Body::point_mass("bob", 2.0)?.with_center_of_mass(Vector3::x())?;
    /// b.add_body(bob, Parent::Ground, Joint::revolute("hinge", Vector3::z()))?;
    /// b.add_force(UniformGravity { acceleration: Vector3::new(0.0, -9.81, 0.0) });
    /// let model = b.build()?;
    /// let (mut ws, mut d) = (Workspace::new(&model), DynamicsDerivatives::new(&model));
    /// model.inverse_dynamics_derivatives(&mut ws, &mut d, 0.0, &[0.0], &[3.0], &[1.0])?;
    /// // τ = m l² θ̈ + m g l cos θ: ∂τ/∂θ = −m g l sin θ = 0, ∂τ/∂θ̈ = m l² = 2.
    /// assert_eq!(d.tau_wrt_udot()[(0, 0)], 2.0);
    /// assert!(d.tau_wrt_q()[(0, 0)].abs() < 1e-15);
    /// assert_eq!(d.tau_wrt_u()[(0, 0)], 0.0);
    /// # Ok::<(), kane::Error>(())
    /// ```
    #[doc(alias = "computeRNEADerivatives")]
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics_derivatives(
        &self,
        ws: &mut Workspace,
        d: &mut DynamicsDerivatives,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &[f64],
    ) -> Result<(), EvalError> {
        check_len("du/dt", self.nu, udot.len())?;
        check_finite("du/dt", udot)?;
        derivatives::inverse_dynamics_derivatives(self, ws, d, t, q, u, udot)
    }

    /// The forward dynamics du/dt at `(t, q, u)` (as [`Model::udot`]) and
    /// its exact derivatives, into `d`:
    ///
    /// ```text
    /// ∂(du/dt)/∂δq = −M⁻¹ ∂τ/∂δq,  ∂(du/dt)/∂u = −M⁻¹ ∂τ/∂u,  ∂(du/dt)/∂τ_applied = M⁻¹
    /// ∂(du/dt)/∂t = −M⁻¹ ∂τ/∂t   (at fixed q, u and applied generalized forces)
    /// ```
    ///
    /// with the derivatives of [`Model::inverse_dynamics_derivatives`] at
    /// du/dt (also left in `d`) and `M` their `∂τ/∂(du/dt)`, factored by
    /// Cholesky (`M = Uᵀ U`; `M⁻¹ = U⁻¹ U⁻ᵀ` formed, the products by matrix
    /// multiplication, O(nu³); `∂/∂t`: [`DynamicsDerivatives::udot_wrt_t`]). Pinocchio's
    /// `computeABADerivatives`; see [`crate::derivatives`].
    ///
    /// Errors: those of [`Model::udot`] and of
    /// [`Model::inverse_dynamics_derivatives`].
    #[doc(alias = "computeABADerivatives")]
    pub fn udot_derivatives(
        &self,
        ws: &mut Workspace,
        d: &mut DynamicsDerivatives,
        t: f64,
        q: &[f64],
        u: &[f64],
    ) -> Result<(), EvalError> {
        derivatives::udot_derivatives(self, ws, d, t, q, u)
    }
}
