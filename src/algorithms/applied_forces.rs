//! The applied forces: every force element's wrenches on bodies and forces
//! on joint coordinates, accumulated into the workspace, and checked finite.

use std::sync::Arc;

use nalgebra::Vector3;

use crate::Model;
use crate::kinematics::Kinematics;
use crate::model::EvalError;
use crate::model::ForceElement;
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
    d.frame_acceleration = Vector3::zeros();
    if model.forces.is_empty() {
        return Ok(());
    }
    accumulate_where(model, kin, d, &model.forces, |_| true)
}

/// The applied forces of the inverse dynamics, with the model's
/// `UniformGravity` folded out ([`FoldedForces`](crate::model::force::FoldedForces)): the other elements (the
/// gravity elements among them alone if `gravity_only`) into the same
/// buffers, and the summed uniform gravity `g` returned for the recursion
/// to fold into the ground's acceleration, as `(any, g)`. `any` false: no
/// element was evaluated and the buffers were not written (they may hold
/// another evaluation's forces: the caller must not read them). A non-finite `g`
/// (the fields' sum overflowed, or a field was built non-finite) is refused.
pub(crate) fn accumulate_folded(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
    gravity_only: bool,
) -> Result<(bool, Vector3<f64>), EvalError> {
    let folded = &model.folded;
    let g = folded.uniform_gravity;
    if !g.iter().all(|x| x.is_finite()) {
        return Err(EvalError::NonFiniteInput {
            source_name:
                "the uniform gravity's acceleration (the sum of the UniformGravity elements)"
                    .to_owned(),
            t: kin.t,
        });
    }
    d.frame_acceleration = Vector3::zeros();
    let any = if gravity_only {
        folded.others.iter().any(|e| e.is_gravity())
    } else {
        !folded.others.is_empty()
    };
    if any {
        accumulate_where(model, kin, d, &folded.others, |e| {
            !gravity_only || e.is_gravity()
        })?;
    }
    Ok((any, g))
}

fn accumulate_where(
    model: &Model,
    kin: &KinematicsBuffers,
    d: &mut DynamicsBuffers,
    elements: &[Arc<dyn ForceElement>],
    keep: impl Fn(&dyn ForceElement) -> bool,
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
    for element in elements.iter().filter(|e| keep(e.as_ref())) {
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
