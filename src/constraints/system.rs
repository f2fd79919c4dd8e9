//! The adapter from a constrained model to the ODE layer: the constrained
//! counterpart of [`MultibodySystem`](crate::MultibodySystem).
//!
//! The state is the full `y = (q, u)` of the tree (length `nq + nu`), and
//! `dy/dt = (dq/dt, du/dt)` with du/dt from Kane's equations with dependent
//! speeds. The equations enforce the constraints at the acceleration level;
//! a [`Projector`] in a post-step hook puts each accepted state back on the
//! position and velocity constraints:
//!
//! ```
//! use kane::constraints::{BallClosure, ConstrainedSystem, ConstraintSet};
//! use kane::ode::{Integrator, Output, PostStep, Rk45, Rk45Options, Tolerances};
//! use kane::{Body, Joint, ModelBuilder, Parent, UniformGravity};
//! use nalgebra::{Isometry3, Vector3};
//!
//! // A double pendulum whose tip is pinned to a ground point: a closed
//! // loop with one degree of freedom (a four-bar with the ground link).
//! let rod = |name: &str| Body::slender_rod(name, 1.0, 1.0, Vector3::x())?
//!     .with_center_of_mass(Vector3::new(0.5, 0.0, 0.0));
//! let mut mb = ModelBuilder::new();
//! let l1 = mb.add_body(rod("l1")?, Parent::Ground, Joint::revolute("j1", Vector3::z()))?;
//! let l2 = mb.add_body(rod("l2")?, l1,
//!     Joint::revolute("j2", Vector3::z()).with_parent_placement(Isometry3::translation(1.0, 0.0, 0.0)))?;
//! mb.add_force(UniformGravity { acceleration: Vector3::new(0.0, -9.81, 0.0) });
//! let model = mb.build()?;
//! let pin = BallClosure::to_ground("pin", l2, Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.2, -0.8, 0.0))
//!     .in_plane(Vector3::z());
//! let set = ConstraintSet::new(&model, vec![Box::new(pin)])?;
//! let mut system = ConstrainedSystem::new(&model, &set)?;
//! let mut y = vec![-0.3, 1.2, 0.5, 0.0];
//! system.assemble(0.0, &mut y, 1e-13)?;
//!
//! let mut projector = system.projector()?;
//! let opts = Rk45Options::with_tol(Tolerances { rtol: 1e-9, atol: 1e-12.into() });
//! let mut stepper = Rk45::new(y.len(), opts)?;
//! let sol = Integrator::new()
//!     .output(Output::Final)
//!     .post_step(|t, y| { projector.project(t, y)?; Ok(PostStep::Modified) })
//!     .run(&mut system, &mut stepper, 0.0, &y, 5.0)?;
//! let (residual, _) = system.position_residual(5.0, &sol.y_final)?;
//! assert!(residual < 1e-12);
//! # Ok::<(), kane::Error>(())
//! ```

use super::{ConstrainedDynamics, ConstraintSet, ConstraintWorkspace};
use crate::error::Error;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::{Model, check_len};
use crate::ode::{OdeError, OdeSystem};

/// A constrained model with its own workspace, as a first-order system
/// `dy/dt = f(t, y)`, `y = (q, u)`. Evaluating it allocates nothing.
#[derive(Debug, Clone)]
pub struct ConstrainedSystem<'m> {
    model: &'m Model,
    set: &'m ConstraintSet,
    ws: ConstraintWorkspace,
    /// Residuals an initial state may have (position, velocity).
    start_tol: (f64, f64),
}

/// The largest position error (m or rad) and velocity residual an initial
/// state may have for [`Integrator::run`](crate::ode::Integrator::run) to
/// integrate a [`ConstrainedSystem`] (see
/// [`ConstrainedSystem::set_start_tolerances`]).
pub const START_TOLERANCE: f64 = 1e-8;

/// Puts states back on the constraints after integration steps, with its
/// own workspace (so that it can live in a post-step hook beside the system
/// being integrated). See [`ConstrainedSystem::projector`].
#[derive(Debug, Clone)]
pub struct Projector<'m> {
    model: &'m Model,
    set: &'m ConstraintSet,
    ws: ConstraintWorkspace,
    /// Newton tolerance on the position errors (m or rad).
    pub position_tol: f64,
}

impl<'m> ConstrainedSystem<'m> {
    /// The system of `model` under the constraints `set`.
    pub fn new(model: &'m Model, set: &'m ConstraintSet) -> Result<ConstrainedSystem<'m>, Error> {
        Ok(ConstrainedSystem {
            model,
            set,
            ws: ConstraintWorkspace::new(model, set)?,
            start_tol: (START_TOLERANCE, START_TOLERANCE),
        })
    }

    /// The largest position error (m or rad) and velocity residual `|A u +
    /// b|` an initial state may have: [`Integrator::run`](crate::ode::Integrator::run)
    /// refuses to start from a state beyond them with
    /// [`ConstraintError::Violated`](super::ConstraintError::Violated)
    /// naming the constraint and its residual (the equations enforce the
    /// constraints only at the acceleration level, so a state off them
    /// would be integrated with the loop open). Default
    /// [`START_TOLERANCE`] for both; put a state on the constraints with
    /// [`assemble`](Self::assemble).
    pub fn set_start_tolerances(&mut self, position_tol: f64, velocity_tol: f64) {
        self.start_tol = (position_tol, velocity_tol);
    }

    /// The model.
    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// The constraints.
    pub fn constraints(&self) -> &'m ConstraintSet {
        self.set
    }

    /// The workspace (to name dependent speeds or set input forces).
    pub fn workspace_mut(&mut self) -> &mut ConstraintWorkspace {
        &mut self.ws
    }

    /// Splits a state `y` into `(q, u)`.
    pub fn split<'y>(&self, y: &'y [f64]) -> Result<(&'y [f64], &'y [f64]), Error> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        Ok(y.split_at(self.model.nq()))
    }

    /// Splits a state `y` into `(q, u)`, mutably (to set the independent
    /// speeds before [`assemble`](Self::assemble), say).
    pub fn split_mut<'y>(&self, y: &'y mut [f64]) -> Result<(&'y mut [f64], &'y mut [f64]), Error> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        Ok(y.split_at_mut(self.model.nq()))
    }

    /// Puts a state on the constraints, in place (see
    /// [`ConstraintSet::assemble`]): normalizes quaternions, Newton on the
    /// position constraints to `tol`, then keeps the independent speeds as
    /// set and solves for the dependent ones. Returns the Newton iterations.
    pub fn assemble(&mut self, t: f64, y: &mut [f64], tol: f64) -> Result<usize, Error> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        let (q, u) = y.split_at_mut(self.model.nq());
        self.set.assemble(self.model, &mut self.ws, t, q, u, tol)
    }

    /// Checks that the state `y` satisfies the constraints (position errors
    /// at most `position_tol`, velocity residuals at most `velocity_tol`):
    /// call it on an initial state, or project it with
    /// [`assemble`](Self::assemble). Errors:
    /// [`ConstraintError::Violated`](super::ConstraintError::Violated)
    /// naming the constraint.
    pub fn check_state(
        &mut self,
        t: f64,
        y: &[f64],
        position_tol: f64,
        velocity_tol: f64,
    ) -> Result<(), Error> {
        let (q, u) = self.split(y)?;
        self.set.check_state(
            self.model,
            &mut self.ws,
            t,
            q,
            u,
            position_tol,
            velocity_tol,
        )
    }

    /// A [`Projector`] for this system, with Newton tolerance 1e-12.
    pub fn projector(&self) -> Result<Projector<'m>, Error> {
        Ok(Projector {
            model: self.model,
            set: self.set,
            ws: ConstraintWorkspace::new(self.model, self.set)?,
            position_tol: 1e-12,
        })
    }

    /// The kinematics (and diagnostics: energy, momentum) at `(t, y)`.
    pub fn kinematics(&mut self, t: f64, y: &[f64]) -> Result<Kinematics<'_>, Error> {
        let (q, u) = self.split(y)?;
        Ok(self.model.kinematics(&mut self.ws.ws, t, q, u)?)
    }

    /// The constrained dynamics at `(t, y)`: du/dt, multipliers, reactions.
    pub fn evaluate(&mut self, t: f64, y: &[f64]) -> Result<ConstrainedDynamics<'_>, Error> {
        let (q, u) = self.split(y)?;
        self.set.evaluate(self.model, &mut self.ws, t, q, u)
    }

    /// Total mechanical energy `T + V` at `(t, y)`, J.
    pub fn energy(&mut self, t: f64, y: &[f64]) -> Result<f64, Error> {
        let kin = self.kinematics(t, y)?;
        Ok(kin.kinetic_energy() + kin.potential_energy()?)
    }

    /// Largest position error and its constraint (see
    /// [`ConstraintSet::position_residual`]).
    pub fn position_residual(&mut self, t: f64, y: &[f64]) -> Result<(f64, Option<usize>), Error> {
        let (q, _) = self.split(y)?;
        self.set.position_residual(self.model, &mut self.ws, t, q)
    }

    /// Largest velocity residual `|A u + b|` and its constraint.
    pub fn velocity_residual(&mut self, t: f64, y: &[f64]) -> Result<(f64, Option<usize>), Error> {
        let (q, u) = self.split(y)?;
        self.set
            .velocity_residual(self.model, &mut self.ws, t, q, u)
    }
}

impl Projector<'_> {
    /// Normalizes the quaternions of `y`, runs Newton on the position
    /// constraints to [`position_tol`](Self::position_tol) and projects the
    /// speeds, in place. In a post-step hook return
    /// [`PostStep::Modified`](crate::ode::PostStep::Modified) after it.
    pub fn project(&mut self, t: f64, y: &mut [f64]) -> Result<(), Error> {
        check_len("y", self.model.nq() + self.model.nu(), y.len())?;
        let (q, u) = y.split_at_mut(self.model.nq());
        // Drift is removed by the smallest change of the speeds (minimum
        // norm), not by keeping some of them as `assemble` does.
        self.model.normalize_quaternions(q)?;
        self.set
            .project_positions(self.model, &mut self.ws, t, q, self.position_tol)?;
        self.set.project_speeds(self.model, &mut self.ws, t, q, u)
    }
}

impl OdeSystem for ConstrainedSystem<'_> {
    fn dim(&self) -> usize {
        self.model.nq() + self.model.nu()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), OdeError> {
        let (q, u) = self.split(y)?;
        check_len("dy/dt", y.len(), dydt.len())?;
        let (qdot, udot) = dydt.split_at_mut(self.model.nq());
        match self
            .set
            .state_derivative(self.model, &mut self.ws, t, q, u, qdot, udot)
        {
            // A finite state thrown far by too long a step: the stepper
            // rejects a non-finite stage and retries shorter.
            Err(Error::Eval(EvalError::Overflow { index, .. })) => {
                udot[index] = f64::INFINITY;
                Ok(())
            }
            other => other.map_err(OdeError::from),
        }
    }

    /// Refuses an initial state off the constraints (beyond the tolerances
    /// of [`ConstrainedSystem::set_start_tolerances`]) with
    /// [`ConstraintError::Violated`](super::ConstraintError::Violated).
    fn check_initial_state(&mut self, t0: f64, y0: &[f64]) -> Result<(), OdeError> {
        let (position_tol, velocity_tol) = self.start_tol;
        self.check_state(t0, y0, position_tol, velocity_tol)
            .map_err(OdeError::from)
    }
}
