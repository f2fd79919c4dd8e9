//! A joint in a model: its description with what the evaluation needs
//! precomputed, checked once when the body is added.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::Joint;
use crate::model::BuildError;

/// A joint with everything the evaluation needs precomputed.
#[derive(Debug, Clone)]
pub(crate) struct JointData {
    pub joint: Joint,
    pub parent: Option<usize>,
    /// Unit axis (revolute, prismatic) or normal (planar), joint-frame
    /// components; zero for the other kinds.
    pub axis: Vector3<f64>,
    /// `Some((i, σ))` when the axis is exactly `σ e_i`, σ = ±1, a coordinate
    /// axis of the joint frame or its opposite: a rotation about it then
    /// mixes only two columns (`Rot(−e_i, θ) = Rot(e_i, −θ)`).
    pub coordinate_axis: Option<(usize, f64)>,
    /// The planar joint's in-plane axes `(e₁, e₂)`, joint-frame components
    /// ([`plane_axes`](super::plane_axes) of the normal); zero for the other kinds.
    pub plane_axes: [Vector3<f64>; 2],
    pub parent_rotation: Matrix3<f64>,
    pub parent_translation: Vector3<f64>,
    pub child_rotation: Matrix3<f64>,
    pub child_translation: Vector3<f64>,
    /// Placement rotations that are exactly the identity are skipped.
    pub parent_rotation_is_identity: bool,
    pub child_rotation_is_identity: bool,
    /// First index of the joint's coordinates in q.
    pub q_offset: usize,
    /// First index of the joint's speeds in u.
    pub u_offset: usize,
    pub nq: usize,
    pub nu: usize,
}

impl JointData {
    /// Checks `joint` (its axis, its drive, its placements), normalizes its
    /// axis, and precomputes what the evaluation needs; its coordinates
    /// start at `q_offset` in q, its speeds at `u_offset` in u. Errors:
    /// [`BuildError::InvalidAxis`], [`BuildError::PrescribedMultiDof`],
    /// [`BuildError::InvalidParameter`] for a non-finite or non-unit placement.
    pub(crate) fn new(
        mut joint: Joint,
        parent: Option<usize>,
        q_offset: usize,
        u_offset: usize,
    ) -> Result<JointData, BuildError> {
        let axis = match joint.kind.axis_mut() {
            Some(axis) => {
                let n = axis.norm();
                // The same rule as for body axes: any finite direction that
                // can be normalized.
                if !(n.is_finite() && n > f64::MIN_POSITIVE.sqrt()) {
                    return Err(BuildError::InvalidAxis {
                        joint: joint.name,
                        axis: [axis.x, axis.y, axis.z],
                    });
                }
                *axis /= n;
                *axis
            }
            None => Vector3::zeros(),
        };
        if joint.is_prescribed() && joint.kind.nu() != 1 {
            return Err(BuildError::PrescribedMultiDof { joint: joint.name });
        }
        for (name, iso) in [
            ("parent_placement", &joint.parent_placement),
            ("child_placement", &joint.child_placement),
        ] {
            let bad = iso
                .translation
                .vector
                .iter()
                .chain(iso.rotation.coords.iter())
                .find(|v| !v.is_finite());
            if let Some(&value) = bad {
                return Err(BuildError::InvalidParameter {
                    context: format!("joint `{}`", joint.name),
                    name,
                    value,
                    reason: "placements must be finite",
                });
            }
            // A `UnitQuaternion` built unchecked may not be unit; a scaled
            // rotation would silently scale the child's geometry.
            let norm = iso.rotation.coords.norm();
            if (norm - 1.0).abs() > 1e-12 {
                return Err(BuildError::InvalidParameter {
                    context: format!("joint `{}`", joint.name),
                    name,
                    value: norm,
                    reason: "the placement's rotation quaternion must have unit norm",
                });
            }
        }
        let plane_axes = joint.kind.plane_axes(&axis);
        let (nq, nu) = (joint.nq(), joint.nu());
        let coordinate_axis = (0..3).find_map(|i| {
            [1.0, -1.0]
                .into_iter()
                .find(|&sign| axis == Vector3::ith(i, sign))
                .map(|sign| (i, sign))
        });
        Ok(JointData {
            parent,
            axis,
            coordinate_axis,
            plane_axes,
            parent_rotation: *joint
                .parent_placement
                .rotation
                .to_rotation_matrix()
                .matrix(),
            parent_translation: joint.parent_placement.translation.vector,
            child_rotation: *joint.child_placement.rotation.to_rotation_matrix().matrix(),
            child_translation: joint.child_placement.translation.vector,
            parent_rotation_is_identity: joint.parent_placement.rotation
                == UnitQuaternion::identity(),
            child_rotation_is_identity: joint.child_placement.rotation
                == UnitQuaternion::identity(),
            q_offset,
            u_offset,
            nq,
            nu,
            joint,
        })
    }
}
