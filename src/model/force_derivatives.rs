//! What a force element tells the exact derivatives of the dynamics
//! ([`Model::inverse_dynamics_derivatives`](crate::Model::inverse_dynamics_derivatives)):
//! how its forces change with the state, in the derivatives' coordinates
//! (the tangent `δq` of [`Model::retract`](crate::Model::retract), and the
//! speeds `u`).
//!
//! Two kinds of contribution cover the built-in elements, and are exact:
//!
//! - a **uniform field** `g` (m/s², E components): the element's wrench on
//!   every body `k` is `m_k g` at its mass centre, which moves with the
//!   body; the derivative pass differentiates it with the body's motion
//!   (`δ(I_k a_g) = δI_k a_g`, `a_g = (0, g)`), exactly;
//! - **generalized stiffness and damping**: `K[r][c] = ∂F_r/∂δq_c` and
//!   `D[r][c] = ∂F_r/∂u_c`, for an element whose generalized active force
//!   `F_r` is a joint-space law (a joint spring-damper).
//!
//! For the explicit time derivatives of the dynamics
//! ([`DynamicsDerivatives::tau_wrt_t`](crate::DynamicsDerivatives::tau_wrt_t))
//! an element states, in
//! [`ForceElement::add_time_derivative`](crate::ForceElement::add_time_derivative),
//! its **generalized time rate** `∂F_r/∂t` at fixed q and u
//! ([`ForceDerivatives::add_generalized_time_rate`]), or nothing for a
//! time-invariant law. The uniform field needs none (it moves with the
//! bodies, which the pass differentiates). An element that keeps that
//! method's default has an unknown time dependence: the time derivatives
//! are then unavailable, naming it (the q and u derivatives are not
//! affected).
//!
//! An element whose forces are body wrenches that depend on the state in
//! any other way (drag, contact, central gravity) has no exact derivative
//! here: its [`ForceElement::add_derivatives`](crate::ForceElement::add_derivatives)
//! keeps the default, which refuses with
//! [`EvalError::DerivativesUnavailable`] naming the element.

use nalgebra::{DMatrix, Vector3};

use super::view::Kinematics;
use crate::model::{BodyId, EvalError};

/// Collects the derivative information of the force elements (see the
/// module docs of [`crate::model::force_derivatives`]).
#[derive(Debug)]
pub struct ForceDerivatives<'a> {
    pub(crate) kin: Kinematics<'a>,
    /// Sum of the uniform fields, m/s², E components.
    pub(crate) uniform_field: &'a mut Vector3<f64>,
    /// `∂F/∂δq`, nu x nu.
    pub(crate) stiffness: &'a mut DMatrix<f64>,
    /// `∂F/∂u`, nu x nu.
    pub(crate) damping: &'a mut DMatrix<f64>,
    /// `∂F/∂t` at fixed q and u, length nu.
    pub(crate) time_rate: &'a mut [f64],
    /// The first element whose time dependence is unknown (its type name).
    pub(crate) time_unknown: &'a mut Option<&'static str>,
}

impl ForceDerivatives<'_> {
    /// Declares that the element applies `m_k g` at every body's mass
    /// centre (`g` in m/s², E components), as
    /// [`UniformGravity`](crate::UniformGravity) does.
    pub fn add_uniform_field(&mut self, g: &Vector3<f64>) {
        *self.uniform_field += g;
    }

    /// Adds `value` to `∂F_r/∂δq_c`: how the element's generalized active
    /// force on speed `r` changes with the tangent coordinate `c` of q.
    /// Errors: [`EvalError::UnknownSpeed`] for `r` or `c` out of range.
    pub fn add_generalized_stiffness(
        &mut self,
        r: usize,
        c: usize,
        value: f64,
    ) -> Result<(), EvalError> {
        self.kin.model.check_speed(r)?;
        self.kin.model.check_speed(c)?;
        self.stiffness[(r, c)] += value;
        Ok(())
    }

    /// Adds `value` to `∂F_r/∂u_c`: how the element's generalized active
    /// force on speed `r` changes with the speed `c`.
    /// Errors: [`EvalError::UnknownSpeed`] for `r` or `c` out of range.
    pub fn add_generalized_damping(
        &mut self,
        r: usize,
        c: usize,
        value: f64,
    ) -> Result<(), EvalError> {
        self.kin.model.check_speed(r)?;
        self.kin.model.check_speed(c)?;
        self.damping[(r, c)] += value;
        Ok(())
    }

    /// Adds `value` to `∂F_r/∂t`: how the element's generalized active
    /// force on speed `r` changes with time at fixed q and u, its law's
    /// explicit time dependence and the one it has through the motion of
    /// prescribed joints (`Σ_p ∂F_r/∂q_p q̇_p + ∂F_r/∂q̇_p q̈_p`) together.
    /// Called from [`ForceElement::add_time_derivative`](crate::ForceElement::add_time_derivative).
    /// Errors: [`EvalError::UnknownSpeed`] for `r` out of range.
    pub fn add_generalized_time_rate(&mut self, r: usize, value: f64) -> Result<(), EvalError> {
        self.kin.model.check_speed(r)?;
        self.time_rate[r] += value;
        Ok(())
    }

    /// Records that the element `element` (its type name) does not state
    /// its time dependence: the default of
    /// [`ForceElement::add_time_derivative`](crate::ForceElement::add_time_derivative).
    /// The first such element is the one the time derivatives name.
    pub(crate) fn time_dependence_unknown(&mut self, element: &'static str) {
        self.time_unknown.get_or_insert(element);
    }

    /// The speed of body `joint`'s free 1-DOF coordinate, or `None` for a
    /// prescribed one (whose joint forces the drive takes up: they do not
    /// enter the generalized forces, so they have no derivative there).
    /// Errors: an unknown body, [`EvalError::InvalidParameter`] for a joint
    /// that is not revolute or prismatic.
    pub fn one_dof_speed(&self, joint: BodyId) -> Result<Option<usize>, EvalError> {
        let k = self.kin.model.check_body(joint)?;
        let j = &self.kin.model.joints[k];
        match j.joint.kind.one_dof() {
            Some(_) => Ok((j.nu == 1).then_some(j.u_offset)),
            None => Err(EvalError::InvalidParameter {
                context: format!("joint `{}`", j.joint.name),
                name: "joint",
                value: joint.index() as f64,
                reason: "joint force elements need a revolute or prismatic joint",
            }),
        }
    }

    /// The kinematics at the state of the derivatives.
    pub fn kinematics(&self) -> &Kinematics<'_> {
        &self.kin
    }
}
