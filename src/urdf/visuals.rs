//! The links' `<visual>` elements.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::description::{Description, Geometry};
use super::{LinkVisual, parse::pose};

/// Each link's drawable visuals in the link frame, and the skipped ones.
pub(super) fn link_visuals(robot: &Description) -> (Vec<LinkVisual>, Vec<String>) {
    use crate::visual::{Color, Geometry as Shape};
    let channel = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    let rgba = |c: &[f64; 4]| Color::rgb(channel(c[0]), channel(c[1]), channel(c[2]));
    let named: HashMap<&str, Color> = robot
        .materials
        .iter()
        .filter_map(|(name, c)| c.as_ref().map(|c| (name.as_str(), rgba(c))))
        .collect();
    let (mut visuals, mut skipped) = (Vec::new(), Vec::new());
    for link in &robot.links {
        for v in &link.visuals {
            let geometry = match &v.geometry {
                Geometry::Box(size) => Shape::Box {
                    size: Vector3::from(*size),
                },
                Geometry::Cylinder { radius, length } => Shape::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
                Geometry::Mesh { filename } => {
                    skipped.push(format!("{}: mesh `{filename}`", link.name));
                    continue;
                }
                Geometry::Capsule => {
                    skipped.push(format!("{}: capsule", link.name));
                    continue;
                }
            };
            let color = v.material.as_ref().and_then(|m| {
                m.color
                    .as_ref()
                    .map(rgba)
                    .or_else(|| named.get(m.name.as_str()).copied())
            });
            visuals.push(LinkVisual {
                link: link.name.clone(),
                geometry,
                origin: pose(&v.origin),
                color,
            });
        }
    }
    (visuals, skipped)
}
