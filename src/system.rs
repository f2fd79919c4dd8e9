//! The adapter from a multibody [`Model`] to the ODE layer.
//!
//! The state is `y = (q, u)`, of length `nq + nu`, and its derivative
//! `(dq/dt, du/dt)`: the kinematic differential equations and Kane's
//! dynamical equations. The ODE layer knows nothing of bodies.

use crate::derivatives::{DynamicsDerivatives, JacobianMethod};
use crate::equations::Dynamics;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::{Model, check_len};
use crate::ode::{OdeError, OdeSystem};
use crate::workspace::Workspace;

/// A [`Model`] with its own [`Workspace`], as a first-order system
/// `dy/dt = f(t, y)`, `y = (q, u)`. Evaluating it allocates nothing.
///
/// ```
/// use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
/// use kane::ode::OdeSystem;
/// use kane::MultibodySystem;
/// let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
/// let mut system = MultibodySystem::new(robot.model());
/// let y = Scenario::seed().initial_state();
/// let mut dydt = vec![0.0; system.dim()];
/// system.rhs(0.0, &y, &mut dydt)?;
/// // dx/dt = u1: the satellite's velocity.
/// assert_eq!(dydt[0], 2.0);
/// # Ok::<(), kane::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct MultibodySystem<'m> {
    model: &'m Model,
    ws: Workspace,
    /// The buffers of the exact Jacobian, when it is selected.
    derivatives: Option<Box<DynamicsDerivatives>>,
}

impl<'m> MultibodySystem<'m> {
    /// The system of `model`, with a workspace sized for it.
    pub fn new(model: &'m Model) -> MultibodySystem<'m> {
        MultibodySystem {
            model,
            ws: Workspace::new(model),
            derivatives: None,
        }
    }

    /// Selects how [`OdeSystem::jacobian`] (used by
    /// [`Radau5`](crate::ode::Radau5)) is formed: by finite differences of
    /// the right-hand side (the default), or exactly
    /// ([`JacobianMethod::Exact`]) from [`Model::udot_derivatives`] and the
    /// kinematic equations, with the chain rule from the raw coordinates to
    /// the tangent:
    ///
    /// ```text
    /// ∂f/∂y = [ ∂(N(q) u)/∂q          N(q)        ]     y = (q, u), dq/dt = N(q) u
    ///         [ ∂(du/dt)/∂δq · ∂δq/∂q  ∂(du/dt)/∂u ]
    /// ```
    ///
    /// (a quaternion's `∂δθ/∂Q = (2/|Q|) [−v̂ | ŵ 1 − [v̂]×]`, the body-frame
    /// rotation vector of the normalized attitude; the equations per joint
    /// kind are in `algorithms/derivatives/chart.rs`). The exact Jacobian
    /// costs one forward dynamics and O(n · nu) tangent directions plus the
    /// solves with M, against nq + nu right-hand sides for the differences,
    /// and needs every force element to offer its derivatives
    /// ([`EvalError::DerivativesUnavailable`] otherwise, which ends the
    /// integration). Allocates the derivative buffers once, here.
    pub fn with_jacobian(mut self, method: JacobianMethod) -> MultibodySystem<'m> {
        self.derivatives = match method {
            JacobianMethod::Exact => Some(Box::new(DynamicsDerivatives::new(self.model))),
            JacobianMethod::FiniteDifference => None,
        };
        self
    }

    /// The Jacobian method selected by [`with_jacobian`](Self::with_jacobian).
    pub fn jacobian_method(&self) -> JacobianMethod {
        match self.derivatives {
            Some(_) => JacobianMethod::Exact,
            None => JacobianMethod::FiniteDifference,
        }
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// Splits a state `y` into `(q, u)`.
    pub fn split<'y>(&self, y: &'y [f64]) -> Result<(&'y [f64], &'y [f64]), EvalError> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        Ok(y.split_at(self.model.nq()))
    }

    /// Normalizes the quaternions of a state `y` in place: the projection to
    /// apply after each accepted step, which keeps them unit to round-off.
    pub fn project(&self, y: &mut [f64]) -> Result<(), EvalError> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        self.model.normalize_quaternions(&mut y[..self.model.nq()])
    }

    /// The kinematics (and diagnostics) at `(t, y)`.
    pub fn kinematics(&mut self, t: f64, y: &[f64]) -> Result<Kinematics<'_>, EvalError> {
        let (q, u) = self.split(y)?;
        self.model.kinematics(&mut self.ws, t, q, u)
    }

    /// Only the kinematic differential equations: writes dq/dt at the state
    /// `y = (q, u)` into `qdot` (length `nq`), without evaluating the
    /// dynamics (for split and symplectic schemes that advance q and u in
    /// turn). The same values as the first `nq` components of
    /// [`rhs`](OdeSystem::rhs); dq/dt does not depend on t.
    ///
    /// ```
    /// use kane::models::space_robot::{Scenario, SpaceRobot, SpaceRobotParams};
    /// use kane::MultibodySystem;
    /// let robot = SpaceRobot::new(&SpaceRobotParams::default())?;
    /// let mut system = MultibodySystem::new(robot.model());
    /// let y = Scenario::seed().initial_state();
    /// let mut qdot = vec![0.0; robot.model().nq()];
    /// system.qdot(&y, &mut qdot)?;
    /// assert_eq!(qdot[0], 2.0); // dx/dt = u1
    /// # Ok::<(), kane::Error>(())
    /// ```
    pub fn qdot(&self, y: &[f64], qdot: &mut [f64]) -> Result<(), EvalError> {
        let (q, u) = self.split(y)?;
        self.model.qdot(q, u, qdot)
    }

    /// Only the dynamical equations: writes du/dt at `(t, y)`, `y = (q, u)`,
    /// into `udot` (length `nu`), without the kinematic differential
    /// equations. The same values as the last `nu` components of
    /// [`rhs`](OdeSystem::rhs).
    pub fn udot(&mut self, t: f64, y: &[f64], udot: &mut [f64]) -> Result<(), EvalError> {
        let (q, u) = self.split(y)?;
        self.model.udot(&mut self.ws, t, q, u, udot)
    }

    /// The full dynamics at `(t, y)`: mass matrix, generalized forces,
    /// accelerations.
    pub fn dynamics(&mut self, t: f64, y: &[f64]) -> Result<Dynamics<'_>, EvalError> {
        let (q, u) = self.split(y)?;
        self.model.dynamics(&mut self.ws, t, q, u)
    }
}

impl MultibodySystem<'_> {
    fn state_derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), EvalError> {
        let (q, u) = self.split(y)?;
        check_len("dy/dt", y.len(), dydt.len())?;
        let (qdot, udot) = dydt.split_at_mut(self.model.nq());
        self.model
            .state_derivative(&mut self.ws, t, q, u, qdot, udot)
    }
}

impl OdeSystem for MultibodySystem<'_> {
    fn dim(&self) -> usize {
        self.model.nq() + self.model.nu()
    }

    /// A model evaluation error travels as [`OdeError::System`] (holding the
    /// [`EvalError`]) and comes back as itself, [`Error::Eval`](crate::Error::Eval),
    /// through `From<OdeError> for kane::Error`.
    ///
    /// An overflow of du/dt at a finite state ([`EvalError::Overflow`], a
    /// trial stage thrown far by too long a step) is handed to the stepper
    /// as the non-finite derivative it is, so that the step is rejected and
    /// retried shorter rather than the run ended.
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        match self.state_derivative(t, y, dydt) {
            Err(EvalError::Overflow { index, .. }) => {
                dydt[self.model.nq() + index] = f64::INFINITY;
                Ok(())
            }
            other => other.map_err(OdeError::from),
        }
    }

    /// Finite differences by default; exact after
    /// [`with_jacobian(JacobianMethod::Exact)`](MultibodySystem::with_jacobian).
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f: &[f64],
        jac: &mut [f64],
        work: &mut [f64],
    ) -> Result<(), OdeError> {
        let model = self.model;
        let Some(d) = self.derivatives.as_deref_mut() else {
            return crate::ode::finite_difference_jacobian(self, t, y, f, jac, work);
        };
        let n = model.nq() + model.nu();
        check_len("y", n, y.len())?;
        check_len("jacobian", n * n, jac.len())?;
        let (q, u) = y.split_at(model.nq());
        crate::algorithms::derivatives::udot_derivatives_with(
            model,
            &mut self.ws,
            d,
            t,
            q,
            u,
            false,
        )?;
        crate::algorithms::derivatives::state_jacobian(model, q, u, d, jac);
        Ok(())
    }
}
