//! What the generator reads from a built [`Model`]: its joints, bodies and
//! force elements as plain data, with everything that has no closed form
//! refused by name.

use nalgebra::{Matrix3, Vector3};

use super::CodegenError;
use crate::Model;
use crate::model::force::ForceForm;
use crate::model::{Drive, JointKind};
use crate::motion::MotionForm;

/// One joint as the traced algorithm uses it.
#[derive(Debug, Clone)]
pub(crate) struct JointPlan {
    pub kind: JointKind,
    pub parent: Option<usize>,
    /// The unit axis (revolute, prismatic) or normal (planar).
    pub axis: Vector3<f64>,
    pub plane_axes: [Vector3<f64>; 2],
    /// Placement rotations, `None` for the identity (nothing to multiply).
    pub parent_rotation: Option<Matrix3<f64>>,
    pub parent_translation: Vector3<f64>,
    pub child_rotation: Option<Matrix3<f64>>,
    pub child_translation: Vector3<f64>,
    pub q_offset: usize,
    pub u_offset: usize,
    pub nq: usize,
    pub nu: usize,
    pub prescribed: Option<MotionForm>,
}

/// One body's mass properties (body frame).
#[derive(Debug, Clone)]
pub(crate) struct BodyPlan {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

/// A spring-damper on a free 1-DOF coordinate: the generalized force
/// `−k (q − rest) − c u` on its speed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SpringPlan {
    pub q_index: usize,
    pub speed: usize,
    pub stiffness: f64,
    pub damping: f64,
    pub rest: f64,
}

/// The whole model.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    pub nq: usize,
    pub nu: usize,
    pub joints: Vec<JointPlan>,
    pub bodies: Vec<BodyPlan>,
    /// Body 0 on a free joint to the ground: the computation runs in its
    /// child-side joint frame (see the kernel).
    pub free_root: bool,
    /// Whether body k is in body 0's subtree.
    pub in_root_subtree: Vec<bool>,
    /// Σ g of the uniform gravity elements, E components.
    pub gravity: Vector3<f64>,
    pub springs: Vec<SpringPlan>,
    /// The parent of each speed in the tree of speeds (the mass matrix's
    /// sparsity).
    pub speed_parent: Vec<Option<usize>>,
    /// The pivot test of the factorization: `d > rtol · M_kk`.
    pub pivot_rtol: f64,
    pub speed_names: Vec<String>,
}

impl Plan {
    /// Reads `model`; a prescribed motion or force element without a closed
    /// form is refused by name.
    pub fn new(model: &Model) -> Result<Plan, CodegenError> {
        let mut joints = Vec::with_capacity(model.joints.len());
        for j in &model.joints {
            let prescribed = match &j.joint.drive {
                Drive::Prescribed(m) => {
                    Some(
                        m.closed_form()
                            .ok_or_else(|| CodegenError::UnsupportedMotion {
                                joint: j.joint.name.clone(),
                                motion: format!("{m:?}"),
                            })?,
                    )
                }
                Drive::Free => None,
            };
            joints.push(JointPlan {
                kind: j.joint.kind,
                parent: j.parent,
                axis: j.axis,
                plane_axes: j.plane_axes,
                parent_rotation: (!j.parent_rotation_is_identity).then_some(j.parent_rotation),
                parent_translation: j.parent_translation,
                child_rotation: (!j.child_rotation_is_identity).then_some(j.child_rotation),
                child_translation: j.child_translation,
                q_offset: j.q_offset,
                u_offset: j.u_offset,
                nq: j.nq,
                nu: j.nu,
                prescribed,
            });
        }
        let mut gravity = Vector3::zeros();
        let mut springs = Vec::new();
        for (index, f) in model.forces.iter().enumerate() {
            match f.closed_form() {
                Some(ForceForm::UniformGravity(g)) => gravity += g.acceleration,
                Some(ForceForm::SpringDamper(s)) => {
                    let k = s.joint.index;
                    let j = model
                        .joints
                        .get(k)
                        .filter(|j| j.joint.kind.one_dof().is_some());
                    let Some(j) = j else {
                        return Err(CodegenError::UnsupportedForceElement {
                            index,
                            element: format!("{f:?}"),
                            reason: "a spring-damper needs a revolute or prismatic joint",
                        });
                    };
                    // On a prescribed coordinate the drive takes the force
                    // up: it changes no du/dt.
                    if j.nu == 1 {
                        springs.push(SpringPlan {
                            q_index: j.q_offset,
                            speed: j.u_offset,
                            stiffness: s.stiffness,
                            damping: s.damping,
                            rest: s.rest,
                        });
                    }
                }
                _ => {
                    return Err(CodegenError::UnsupportedForceElement {
                        index,
                        element: format!("{f:?}"),
                        reason: "the element has no closed form (ForceElement::closed_form)",
                    });
                }
            }
        }
        let nb = model.bodies.len();
        Ok(Plan {
            nq: model.nq,
            nu: model.nu,
            joints,
            bodies: model
                .bodies
                .iter()
                .map(|b| BodyPlan {
                    mass: b.mass(),
                    com: *b.center_of_mass(),
                    inertia: *b.inertia(),
                })
                .collect(),
            free_root: model.frame_root,
            in_root_subtree: (0..nb).map(|k| model.supports(0, k)).collect(),
            gravity,
            springs,
            speed_parent: model.speed_parent.clone(),
            pivot_rtol: crate::math::PIVOT_RTOL,
            speed_names: model.speed_names.clone(),
        })
    }
}
