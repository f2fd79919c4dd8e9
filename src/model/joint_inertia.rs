//! The build-time check that every joint speed moves some inertia: a body
//! with zero rotational inertia about an axis its joint rotates it about
//! (a point mass on a free or spherical joint at its mass centre, a free
//! slender rod, a hinge along a rod) gives a singular mass matrix whatever
//! the state.
//!
//! What can be decided from the model alone: a speed moves exactly its
//! joint's subtree, so the check is exact when that subtree is rigid (the
//! body and the descendants welded to it by fixed joints, merged into one
//! composite). A subtree with a moving descendant (a free, revolute,
//! prismatic, spherical, planar or prescribed joint below) is not checked here: the
//! descendants may supply the missing inertia in some configurations and not
//! in others. Such a singularity is reported by the first evaluation, as
//! [`EvalError::MassMatrixNotPositiveDefinite`](crate::EvalError::MassMatrixNotPositiveDefinite) naming the body and joint.
//!
//! For the rigid composite of mass `m`, central inertia `I_c` and inertia
//! `I_O` about the joint origin (the axis of a revolute joint passes through
//! it), the speeds' block of the mass matrix is singular exactly when
//!
//! - free joint: `I_c` is singular (rotation about a line through the mass
//!   centre with no inertia about it; the translation speeds cannot
//!   compensate, they already span every translation);
//! - spherical joint: `I_O` is singular (all the mass on one line through
//!   the joint origin, with no inertia about it);
//! - revolute joint: `a · I_O a = 0` for the axis `a`;
//! - planar joint: `n · I_c n = 0` for the normal `n` (rotation about the
//!   parallel line through the mass centre with no inertia about it; the
//!   in-plane translations span every in-plane velocity of the mass centre);
//!
//! - prismatic joint, and the translations of a free joint: the mass is
//!   zero (a [`Body::massless`] with nothing massive welded to it);
//!
//! and never for fixed joints.
//! "Singular" is taken as at most [`SINGULAR_RTOL`] of the largest principal
//! moment of `I_O`: the exact zero of a rod's axial inertia comes out of
//! floating point at about 1e-16 of it.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::model::BuildError;
use crate::model::joint::InertiaTest;
use crate::model::{Body, JointData, JointKind};

/// Relative size below which a principal moment counts as zero.
pub(crate) const SINGULAR_RTOL: f64 = 1e-12;

/// Checks every body whose subtree is rigid (see the module docs); `parent`
/// is the parent array (parents before children).
pub(crate) fn check(
    bodies: &[Body],
    joints: &[JointData],
    parent: &[Option<usize>],
) -> Result<(), BuildError> {
    let n = bodies.len();
    // The rigid composite of each subtree in its root's body frame, `None`
    // once a moving joint is found below. Children have larger indices: a
    // reverse sweep completes every subtree before merging it into its
    // parent.
    let mut composite: Vec<Option<Body>> = bodies.iter().cloned().map(Some).collect();
    for c in (0..n).rev() {
        let Some(p) = parent[c] else { continue };
        // A weld: the only kind without a degree of freedom.
        let welded = joints[c].joint.kind.nq() == 0;
        match (welded, &composite[c], &composite[p]) {
            (true, Some(child), Some(body)) => {
                let pose = joints[c].joint.parent_placement * joints[c].joint.child_placement;
                composite[p] = Some(body.merged_with(child, &pose)?);
            }
            (true, _, None) => {}
            _ => composite[p] = None,
        }
    }
    for (k, j) in joints.iter().enumerate() {
        let Some(body) = &composite[k] else { continue };
        if j.nu == 0 {
            continue; // fixed or prescribed: no speed
        }
        if body.mass() <= 0.0
            && matches!(
                j.joint.kind,
                JointKind::Free | JointKind::Prismatic { .. } | JointKind::Planar { .. }
            )
        {
            return Err(BuildError::MasslessTranslation {
                body: bodies[k].name().to_owned(),
                joint: j.joint.name.clone(),
            });
        }
        if let Some(axis) = singular_axis(body, j) {
            return Err(BuildError::SingularJointInertia {
                body: bodies[k].name().to_owned(),
                joint: j.joint.name.clone(),
                axis: [axis.x, axis.y, axis.z],
            });
        }
    }
    Ok(())
}

/// A body-frame unit axis about which joint `j` rotates `body` with no
/// inertia, if any.
fn singular_axis(body: &Body, j: &JointData) -> Option<Vector3<f64>> {
    let placement = &j.joint.child_placement;
    // The joint origin and the joint-frame axis in body-frame components
    // (the child placement maps body-frame to joint-frame components).
    let origin = placement.inverse_transform_point(&Point3::origin()).coords;
    let i_o = body.inertia_about(&origin);
    let scale = largest_eigenvalue(&i_o);
    let tol = SINGULAR_RTOL * scale;
    match j.joint.kind.inertia_test() {
        InertiaTest::Central => smallest_eigenpair(body.inertia()).filter(|(ev, _)| *ev <= tol),
        InertiaTest::AboutOrigin => smallest_eigenpair(&i_o).filter(|(ev, _)| *ev <= tol),
        InertiaTest::AxisAboutOrigin => {
            let a = placement.inverse_transform_vector(&j.axis);
            (a.dot(&(i_o * a)) <= tol).then_some((0.0, a))
        }
        InertiaTest::AxisCentral => {
            let a = placement.inverse_transform_vector(&j.axis);
            (a.dot(&(body.inertia() * a)) <= tol).then_some((0.0, a))
        }
        InertiaTest::None => None,
    }
    .map(|(_, axis)| axis)
}

fn largest_eigenvalue(m: &Matrix3<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.max()
}

/// The smallest eigenvalue of a symmetric matrix and a unit eigenvector.
fn smallest_eigenpair(m: &Matrix3<f64>) -> Option<(f64, Vector3<f64>)> {
    let e = SymmetricEigen::new(*m);
    let i = e.eigenvalues.imin();
    Some((e.eigenvalues[i], e.eigenvectors.column(i).into_owned()))
}
