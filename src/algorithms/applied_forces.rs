//! The applied forces: every force element's wrenches on bodies and forces
//! on joint coordinates, accumulated into the workspace, and checked finite.

use crate::Model;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::force::ForceAccumulator;
use crate::spatial::Force;
use crate::workspace::{DynamicsBuffers, KinematicsBuffers};

/// Fills `d.external`, `d.joint_forces` and `d.prescribed_joint_forces` from
/// the model's force elements. Without force elements the buffers stay zero
/// from `Workspace::new` on (the backward pass only adds zeros to them), and
/// nothing is done.
pub(crate) fn accumulate(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
) -> Result<(), EvalError> {
    d.frame_acceleration = nalgebra::Vector3::zeros();
    if model.forces.is_empty() {
        return Ok(());
    }
    accumulate_where(model, kin, d, |_| true)
}

/// The applied forces of the gravity elements alone
/// ([`ForceElement::is_gravity`](crate::ForceElement::is_gravity)), into the
/// same buffers (always zeroed first: other elements may have left forces
/// in them).
pub(crate) fn accumulate_gravity(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
) -> Result<(), EvalError> {
    accumulate_where(model, kin, d, |e| e.is_gravity())
}

fn accumulate_where(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
    keep: impl Fn(&dyn crate::ForceElement) -> bool,
) -> Result<(), EvalError> {
    d.external.iter_mut().for_each(|w| *w = Force::ZERO);
    d.joint_forces.iter_mut().for_each(|f| *f = 0.0);
    d.prescribed_joint_forces.iter_mut().for_each(|f| *f = 0.0);
    let view = Kinematics { model, buf: kin };
    let mut acc = ForceAccumulator {
        kin: view,
        wrenches: &mut d.external,
        generalized: &mut d.joint_forces,
        on_prescribed: &mut d.prescribed_joint_forces,
        frame_acceleration: (d.free_fall && model.frame_root).then_some(&mut d.frame_acceleration),
    };
    for element in model.forces.iter().filter(|e| keep(e.as_ref())) {
        element.accumulate(&view, &mut acc)?;
    }
    check_forces_finite(model, kin.t, d)
}

/// A NaN force would silently poison du/dt: report the body or speed.
fn check_forces_finite(model: &Model, t: f64, d: &DynamicsBuffers) -> Result<(), EvalError> {
    let finite = |v: &nalgebra::Vector3<f64>| v.iter().all(|x| x.is_finite());
    if let Some(k) = d
        .external
        .iter()
        .position(|w| !(finite(&w.ang) && finite(&w.lin)))
    {
        return Err(EvalError::NonFiniteInput {
            source_name: format!(
                "the force elements acting on body `{}`",
                model.bodies[k].name()
            ),
            t,
        });
    }
    if let Some(k) = d
        .prescribed_joint_forces
        .iter()
        .position(|f| !f.is_finite())
    {
        return Err(EvalError::NonFiniteInput {
            source_name: format!("the joint forces on joint `{}`", model.joints[k].joint.name),
            t,
        });
    }
    if let Some(r) = d.joint_forces.iter().position(|f| !f.is_finite()) {
        return Err(EvalError::NonFiniteInput {
            source_name: format!("the joint forces on speed `{}`", model.speed_names[r]),
            t,
        });
    }
    Ok(())
}
