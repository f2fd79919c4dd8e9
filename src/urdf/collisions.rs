//! The links' `<collision>` elements, as contact shapes.

use nalgebra::Vector3;

use super::LinkCollision;
use super::description::{Description, Geometry};
use super::parse::pose;
use crate::contact::Shape;

/// Each link's collision shapes kane's contact supports (boxes, spheres)
/// in the link frame, and the skipped ones as `link: what`.
pub(super) fn link_collisions(robot: &Description) -> (Vec<LinkCollision>, Vec<String>) {
    let (mut shapes, mut skipped) = (Vec::new(), Vec::new());
    for link in &robot.links {
        for c in &link.collisions {
            let shape = match &c.geometry {
                Geometry::Box(size) => Shape::Box {
                    half_extents: Vector3::from(*size) * 0.5,
                },
                Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
                Geometry::Cylinder { .. } => {
                    skipped.push(format!("{}: cylinder (no cylinder contact)", link.name));
                    continue;
                }
                Geometry::Mesh { filename } => {
                    skipped.push(format!("{}: mesh `{filename}`", link.name));
                    continue;
                }
                Geometry::Capsule => {
                    skipped.push(format!("{}: capsule (no dimensions in URDF)", link.name));
                    continue;
                }
            };
            shapes.push(LinkCollision {
                link: link.name.clone(),
                shape,
                origin: pose(&c.origin),
            });
        }
    }
    (shapes, skipped)
}
