//! Checks and conversions of the raw URDF text and values.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::*;

/// Deepest element nesting accepted. URDF needs about 5 levels
/// (robot/link/visual/geometry/mesh); the XML layers below recurse once per
/// level, so a pathological depth would overflow the stack and abort.
pub(super) const MAX_NESTING: usize = 64;

/// Refuses elements nested deeper than [`MAX_NESTING`], by one linear scan
/// of the tags (comments, CDATA, processing instructions and quoted
/// attribute values skipped). Malformed markup is left to the parser.
pub(super) fn check_nesting(text: &str) -> Result<(), UrdfError> {
    let b = text.as_bytes();
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    let (mut i, mut depth) = (0, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // A start tag: find its end outside quoted attribute values.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j < b.len() && b[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(UrdfError::Parse {
                        message: format!("elements are nested deeper than {MAX_NESTING} levels"),
                    });
                }
            }
            i = j + 1;
        }
    }
    Ok(())
}

pub(super) fn finite3(
    element: &'static str,
    name: &str,
    attribute: &'static str,
    v: &[f64; 3],
) -> Result<Vector3<f64>, UrdfError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(UrdfError::NonFinite {
            element,
            name: name.to_owned(),
            attribute,
            value,
        }),
        None => Ok(Vector3::new(v[0], v[1], v[2])),
    }
}

/// A URDF pose: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
pub(super) fn pose(
    element: &'static str,
    name: &str,
    p: &urdf_rs::Pose,
) -> Result<Isometry3<f64>, UrdfError> {
    let xyz = finite3(element, name, "origin xyz", &p.xyz)?;
    let rpy = finite3(element, name, "origin rpy", &p.rpy)?;
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rpy.z)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), rpy.y)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), rpy.x);
    Ok(Isometry3::from_parts(Translation3::from(xyz), rotation))
}

/// Composes two placements, renormalizing the quaternion so that long
/// chains of welded frames stay within the builder's unit-norm check.
pub(super) fn compose(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Isometry3<f64> {
    let c = a * b;
    Isometry3::from_parts(
        c.translation,
        UnitQuaternion::new_normalize(c.rotation.into_inner()),
    )
}
