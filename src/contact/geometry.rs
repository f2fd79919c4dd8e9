//! Contact geometry: the shapes a body (or the ground) collides with, each
//! placed in its body frame.
//!
//! A [`ContactGeometry`] is a [`Shape`] on a [`Parent`] (a body, or the
//! ground, whose frame is E) at a pose `X_B_G` (an [`Isometry3`], the shape's
//! frame G in the body frame B, translation in m). The shapes are described
//! in their own frame G:
//!
//! | shape | in G |
//! |---|---|
//! | [`Shape::Sphere`] | centre at the origin, radius `r` |
//! | [`Shape::Capsule`] | the points within `r` of the segment from `(0, 0, −l)` to `(0, 0, l)` (axis z, half-length `l`) |
//! | [`Shape::Box`] | `|x| ≤ a`, `|y| ≤ b`, `|z| ≤ c` (half-extents `(a, b, c)`) |
//! | [`Shape::HalfSpace`] | `z ≤ 0`: the plane z = 0 with outward normal +z (a ground plane) |

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::model::{BuildError, Parent};

/// A contact shape in its own frame G.
///
/// | shape | in G |
/// |---|---|
/// | [`Shape::Sphere`] | centre at the origin, radius `r` |
/// | [`Shape::Capsule`] | the points within `r` of the segment from `(0, 0, −l)` to `(0, 0, l)` (axis z, half-length `l`) |
/// | [`Shape::Box`] | `|x| ≤ a`, `|y| ≤ b`, `|z| ≤ c` (half-extents `(a, b, c)`) |
/// | [`Shape::HalfSpace`] | `z ≤ 0`: the plane z = 0 with outward normal +z (a ground plane) |
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Shape {
    /// A sphere of radius `radius` (m) about G's origin.
    Sphere {
        /// Radius, m (finite, > 0).
        radius: f64,
    },
    /// A capsule: the points within `radius` of the segment between
    /// `(0, 0, ±half_length)` in G.
    Capsule {
        /// Radius, m (finite, > 0).
        radius: f64,
        /// Half the length of the axis segment, m (finite, ≥ 0; 0 is a sphere).
        half_length: f64,
    },
    /// A box `|x_i| ≤ half_extents_i` in G.
    Box {
        /// Half-extents along G's x, y, z, m (finite, > 0).
        half_extents: Vector3<f64>,
    },
    /// The half-space `z ≤ 0` of G, outward normal +z: a ground plane.
    HalfSpace,
}

impl Shape {
    /// Whether the shape is bounded (all but [`Shape::HalfSpace`]).
    pub fn is_bounded(&self) -> bool {
        !matches!(self, Shape::HalfSpace)
    }

    /// The shape's kind as a word, for messages and reports.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Box { .. } => "box",
            Shape::HalfSpace => "half-space",
        }
    }
}

/// A shape attached to a body or to the ground, placed in its frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactGeometry {
    name: String,
    parent: Parent,
    pose: Isometry3<f64>,
    shape: Shape,
}

fn invalid(name: &str, what: &'static str, value: f64, reason: &'static str) -> BuildError {
    BuildError::InvalidParameter {
        context: format!("contact geometry `{name}`"),
        name: what,
        value,
        reason,
    }
}

fn positive(name: &str, what: &'static str, value: f64) -> Result<(), BuildError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, what, value, "must be finite and positive"))
    }
}

impl ContactGeometry {
    /// The shape `shape` on `parent` at the pose `pose` (G in the parent's
    /// frame; for the ground, in E).
    ///
    /// Errors: [`BuildError::InvalidParameter`] naming the geometry for a
    /// radius or half-extent that is not finite and positive, a negative or
    /// non-finite half-length, a non-finite pose.
    pub fn new(
        name: impl Into<String>,
        parent: Parent,
        pose: Isometry3<f64>,
        shape: Shape,
    ) -> Result<ContactGeometry, BuildError> {
        let name = name.into();
        match shape {
            Shape::Sphere { radius } => positive(&name, "radius", radius)?,
            Shape::Capsule {
                radius,
                half_length,
            } => {
                positive(&name, "radius", radius)?;
                if !(half_length.is_finite() && half_length >= 0.0) {
                    return Err(invalid(
                        &name,
                        "half_length",
                        half_length,
                        "must be finite and non-negative",
                    ));
                }
            }
            Shape::Box { half_extents } => {
                for h in half_extents.iter() {
                    positive(&name, "half_extents", *h)?;
                }
            }
            Shape::HalfSpace => {}
        }
        let t = pose.translation.vector;
        let r = pose.rotation.coords;
        if let Some(v) = t.iter().chain(r.iter()).find(|v| !v.is_finite()) {
            return Err(invalid(&name, "pose", *v, "must be finite"));
        }
        // Renormalize: a pose built from a slightly non-unit quaternion
        // would otherwise scale the shape.
        let pose = Isometry3::from_parts(
            pose.translation,
            UnitQuaternion::new_normalize(pose.rotation.into_inner()),
        );
        Ok(ContactGeometry {
            name,
            parent,
            pose,
            shape,
        })
    }

    /// A sphere of radius `radius` centred at `center` (parent frame, m).
    pub fn sphere(
        name: impl Into<String>,
        parent: Parent,
        center: Vector3<f64>,
        radius: f64,
    ) -> Result<ContactGeometry, BuildError> {
        let pose = Isometry3::from_parts(Translation3::from(center), UnitQuaternion::identity());
        ContactGeometry::new(name, parent, pose, Shape::Sphere { radius })
    }

    /// A box of half-extents `half_extents` (m) at `pose` in the parent frame.
    pub fn cuboid(
        name: impl Into<String>,
        parent: Parent,
        pose: Isometry3<f64>,
        half_extents: Vector3<f64>,
    ) -> Result<ContactGeometry, BuildError> {
        ContactGeometry::new(name, parent, pose, Shape::Box { half_extents })
    }

    /// The ground plane `z = height` of E (outward normal +z), on the ground.
    pub fn ground_plane(
        name: impl Into<String>,
        height: f64,
    ) -> Result<ContactGeometry, BuildError> {
        let pose = Isometry3::translation(0.0, 0.0, height);
        ContactGeometry::new(name, Parent::Ground, pose, Shape::HalfSpace)
    }

    /// The geometry's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The body carrying it, or the ground.
    pub fn parent(&self) -> Parent {
        self.parent
    }

    /// Its pose in the parent's frame (E for the ground).
    pub fn pose(&self) -> &Isometry3<f64> {
        &self.pose
    }

    /// The shape.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }
}

/// A geometry placed in E for one evaluation: rotation `R_E_G` and the
/// origin of G relative to the computation origin O' (m).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Placed {
    pub rotation: Matrix3<f64>,
    pub origin: Vector3<f64>,
}

impl Placed {
    pub(crate) const IDENTITY: Placed = Placed {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        origin: Vector3::new(0.0, 0.0, 0.0),
    };

    /// G's z axis in E (a capsule's axis, a half-space's outward normal).
    #[inline]
    pub(crate) fn z_axis(&self) -> Vector3<f64> {
        self.rotation.column(2).into_owned()
    }
}

/// The axis-aligned bounding box of a bounded shape placed at `g`, as
/// (min, max) relative to O'; `None` for a half-space.
pub(crate) fn bounding_box(shape: &Shape, g: &Placed) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let half = match *shape {
        Shape::Sphere { radius } => Vector3::repeat(radius),
        Shape::Capsule {
            radius,
            half_length,
        } => g.z_axis().abs() * half_length + Vector3::repeat(radius),
        Shape::Box { half_extents } => g.rotation.abs() * half_extents,
        Shape::HalfSpace => return None,
    };
    Some((g.origin - half, g.origin + half))
}
