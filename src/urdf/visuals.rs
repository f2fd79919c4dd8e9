//! The links' `<visual>` elements.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::{parse::*, *};
use crate::error::Error;

/// Each link's drawable visuals in the link frame, and the skipped ones.
pub(super) fn link_visuals(
    robot: &urdf_rs::Robot,
) -> Result<(Vec<LinkVisual>, Vec<String>), Error> {
    use crate::visual::{Color, Geometry};
    let channel = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    let rgba = |c: &urdf_rs::Color| {
        Color::rgb(
            channel(c.rgba.0[0]),
            channel(c.rgba.0[1]),
            channel(c.rgba.0[2]),
        )
    };
    let named: HashMap<&str, Color> = robot
        .materials
        .iter()
        .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(c))))
        .collect();
    let (mut visuals, mut skipped) = (Vec::new(), Vec::new());
    for link in &robot.links {
        for v in &link.visual {
            let geometry = match &v.geometry {
                urdf_rs::Geometry::Box { size } => Geometry::Box {
                    size: Vector3::from(size.0),
                },
                urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, .. } => {
                    skipped.push(format!("{}: mesh `{filename}`", link.name));
                    continue;
                }
                urdf_rs::Geometry::Capsule { .. } => {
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
                origin: pose("visual", &link.name, &v.origin)?,
                color,
            });
        }
    }
    Ok((visuals, skipped))
}
