//! The visual model: what each body looks like, keyed by body.

use std::f64::consts::PI;

use nalgebra::{Isometry3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};

use super::VisualError;
use crate::model::body::Shape;
use crate::{Body, BodyId, Model};

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Color {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

impl Color {
    /// The colour `(r, g, b)`.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b }
    }

    /// `#rrggbb`.
    pub fn hex(&self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// The colour of body `index` in the default palette (cycles after 8).
    pub fn palette(index: usize) -> Color {
        const PALETTE: [Color; 8] = [
            Color::rgb(0x4c, 0x72, 0xb0),
            Color::rgb(0xdd, 0x84, 0x52),
            Color::rgb(0x55, 0xa8, 0x68),
            Color::rgb(0xc4, 0x4e, 0x52),
            Color::rgb(0x81, 0x72, 0xb3),
            Color::rgb(0x93, 0x78, 0x60),
            Color::rgb(0xda, 0x8b, 0xc3),
            Color::rgb(0xcc, 0xb9, 0x74),
        ];
        PALETTE[index % PALETTE.len()]
    }
}

/// A solid to draw, in its own frame (see [`Visual::placement`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Geometry {
    /// A box centred at the origin with these edge lengths along x, y, z, m.
    Box {
        /// Edge lengths, m (non-negative).
        size: Vector3<f64>,
    },
    /// A cylinder along z, centred at the origin (URDF's convention).
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length, m.
        length: f64,
    },
    /// A thin rod along z, centred at the origin, drawn as a line whose
    /// width is the projected diameter `2 radius` (at least 1.5 pixels).
    Rod {
        /// Length, m.
        length: f64,
        /// Radius, m.
        radius: f64,
    },
    /// A sphere centred at the origin.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

impl Geometry {
    /// Radius of the smallest sphere about the origin that holds the solid, m.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Geometry::Box { size } => 0.5 * size.norm(),
            Geometry::Cylinder { radius, length } => radius.hypot(0.5 * length),
            Geometry::Rod { length, radius } => 0.5 * length + radius,
            Geometry::Sphere { radius } => radius,
        }
    }

    fn check(&self) -> Result<(), VisualError> {
        let values: Vec<(&'static str, f64)> = match *self {
            Geometry::Box { size } => {
                vec![("size.x", size.x), ("size.y", size.y), ("size.z", size.z)]
            }
            Geometry::Cylinder { radius, length } | Geometry::Rod { length, radius } => {
                vec![("radius", radius), ("length", length)]
            }
            Geometry::Sphere { radius } => vec![("radius", radius)],
        };
        for (name, value) in values {
            if !(value.is_finite() && value >= 0.0) {
                return Err(VisualError::InvalidParameter {
                    context: "visual geometry".into(),
                    name,
                    value,
                    reason: "must be finite and non-negative",
                });
            }
        }
        Ok(())
    }
}

/// One solid attached to a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Visual {
    /// The solid.
    pub geometry: Geometry,
    /// Pose of the solid's frame in the body frame (maps solid components to
    /// body components; translation in m).
    pub placement: Isometry3<f64>,
    /// Its colour (shaded by the light when drawn).
    pub color: Color,
}

impl Visual {
    /// A visual, checked: lengths finite and non-negative, placement finite.
    pub fn new(
        geometry: Geometry,
        placement: Isometry3<f64>,
        color: Color,
    ) -> Result<Visual, VisualError> {
        geometry.check()?;
        let finite = placement.translation.vector.iter().all(|v| v.is_finite())
            && placement.rotation.coords.iter().all(|v| v.is_finite());
        if !finite {
            return Err(VisualError::InvalidParameter {
                context: "visual placement".into(),
                name: "placement",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        Ok(Visual {
            geometry,
            placement,
            color,
        })
    }
}

/// What every body of a model looks like: a list of [`Visual`]s per body,
/// indexed by [`BodyId`], kept apart from the dynamics.
///
/// ```
/// use kane::visual::{Color, Geometry, Visual, VisualModel};
/// use kane::{Body, Joint, ModelBuilder, Parent};
/// use nalgebra::{Isometry3, Vector3};
/// let mut b = ModelBuilder::new();
/// let base = b.add_body(
///     Body::cuboid("base", 1.0, Vector3::new(0.4, 0.2, 0.2))?,
///     Parent::Ground,
///     Joint::free("float"),
/// )?;
/// let model = b.build()?;
/// let mut visuals = VisualModel::from_model(&model);
/// // The default: the box the inertia was computed from.
/// assert!(matches!(visuals.visuals(base)?[0].geometry, Geometry::Box { .. }));
/// // Add an antenna.
/// let mast = Visual::new(
///     Geometry::Rod { length: 0.5, radius: 0.005 },
///     Isometry3::translation(0.0, 0.0, 0.35),
///     Color::rgb(40, 40, 40),
/// )?;
/// visuals.push(base, mast)?;
/// assert_eq!(visuals.visuals(base)?.len(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VisualModel {
    /// The tag of the model the visuals were made for (its ids only).
    model: u64,
    names: Vec<String>,
    visuals: Vec<Vec<Visual>>,
}

impl VisualModel {
    /// No visuals for any body of `model` (bodies without visuals are not
    /// drawn).
    pub fn empty(model: &Model) -> VisualModel {
        VisualModel {
            model: model.id,
            names: model
                .body_ids()
                .filter_map(|id| model.body(id).ok())
                .map(|b| b.name().to_owned())
                .collect(),
            visuals: vec![Vec::new(); model.num_bodies()],
        }
    }

    /// Defaults derived from the bodies, in palette colours by body index:
    ///
    /// * a body built by a shape constructor gets that solid at its mass
    ///   centre ([`Body::shape`]): a box, a rod (radius 2 % of its length),
    ///   a cylinder or a sphere;
    /// * any other body with a non-zero inertia gets its equivalent-inertia
    ///   box (the homogeneous box of the same mass and principal moments,
    ///   along the principal axes, at the mass centre: edge
    ///   `a_i = sqrt(6 (I_j + I_k − I_i) / m)`);
    /// * a point mass gets a sphere of radius 5 % of the model's size `L`
    ///   (the largest joint offset, mass-centre offset or shape diameter; 1 m
    ///   if all are zero);
    /// * a body without a recorded shape whose mass centre is away from its
    ///   frame origin also gets a rod (radius 1 % of `L`) from the origin to
    ///   the mass centre, so that a pendulum shows its arm.
    pub fn from_model(model: &Model) -> VisualModel {
        let mut out = VisualModel::empty(model);
        let size = model_size(model);
        for (k, id) in model.body_ids().enumerate() {
            let Ok(body) = model.body(id) else { continue };
            out.visuals[k] = default_visuals(body, Color::palette(k), size);
        }
        out
    }

    /// Number of bodies.
    pub fn num_bodies(&self) -> usize {
        self.visuals.len()
    }

    /// Name of body `id`, as in the model.
    pub fn body_name(&self, id: BodyId) -> Result<&str, VisualError> {
        let k = self.check(id)?;
        Ok(&self.names[k])
    }

    /// The visuals of body `id`.
    pub fn visuals(&self, id: BodyId) -> Result<&[Visual], VisualError> {
        let k = self.check(id)?;
        Ok(&self.visuals[k])
    }

    /// Adds a visual to body `id`.
    pub fn push(&mut self, id: BodyId, visual: Visual) -> Result<(), VisualError> {
        let k = self.check(id)?;
        self.visuals[k].push(visual);
        Ok(())
    }

    /// Replaces the visuals of body `id` (an empty list hides it).
    pub fn set(&mut self, id: BodyId, visuals: Vec<Visual>) -> Result<(), VisualError> {
        let k = self.check(id)?;
        self.visuals[k] = visuals;
        Ok(())
    }

    /// Gives every visual of body `id` the colour `color`.
    pub fn set_color(&mut self, id: BodyId, color: Color) -> Result<(), VisualError> {
        let k = self.check(id)?;
        for v in &mut self.visuals[k] {
            v.color = color;
        }
        Ok(())
    }

    pub(crate) fn names(&self) -> &[String] {
        &self.names
    }

    pub(crate) fn all(&self) -> &[Vec<Visual>] {
        &self.visuals
    }

    fn check(&self, id: BodyId) -> Result<usize, VisualError> {
        let k = id.index();
        if id.model != self.model {
            Err(VisualError::ForeignBody { index: k })
        } else if k < self.visuals.len() {
            Ok(k)
        } else {
            Err(VisualError::UnknownBody {
                index: k,
                bodies: self.visuals.len(),
            })
        }
    }
}

/// The rotation that maps z to the unit vector `axis` (a half turn about x
/// for `-z`, where the shortest arc is not unique).
fn z_to(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), axis)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI))
}

/// The largest length in the model's description, m: joint offsets,
/// mass-centre offsets and shape sizes (1 m if all are zero).
fn model_size(model: &Model) -> f64 {
    let mut size: f64 = 0.0;
    for id in model.body_ids() {
        if let Ok(joint) = model.joint(id) {
            size = size
                .max(joint.parent_placement().translation.vector.norm())
                .max(joint.child_placement().translation.vector.norm());
        }
        if let Ok(body) = model.body(id) {
            size = size.max(body.center_of_mass().norm());
            if let Some(shape) = body.shape() {
                size = size.max(shape_size(shape));
            }
        }
    }
    if size > 0.0 && size.is_finite() {
        size
    } else {
        1.0
    }
}

/// The largest extent of a recorded solid, m: its diameter (a box's
/// diagonal, a rod's length).
fn shape_size(shape: &Shape) -> f64 {
    match *shape {
        Shape::Cuboid { dims } => dims.norm(),
        Shape::SlenderRod { length, .. } => length,
        Shape::SolidCylinder { radius, length, .. } => (2.0 * radius).hypot(length),
        Shape::Sphere { radius } => 2.0 * radius,
    }
}

/// The solid of a recorded shape and its rotation in the body frame.
fn shape_geometry(shape: &Shape) -> (Geometry, UnitQuaternion<f64>) {
    match *shape {
        Shape::Cuboid { dims } => (Geometry::Box { size: dims }, UnitQuaternion::identity()),
        Shape::SlenderRod { length, axis } => (
            Geometry::Rod {
                length,
                radius: 0.02 * length,
            },
            z_to(&axis),
        ),
        Shape::SolidCylinder {
            radius,
            length,
            axis,
        } => (Geometry::Cylinder { radius, length }, z_to(&axis)),
        Shape::Sphere { radius } => (Geometry::Sphere { radius }, UnitQuaternion::identity()),
    }
}

fn default_visuals(body: &Body, color: Color, size: f64) -> Vec<Visual> {
    let c = *body.center_of_mass();
    let at = |rotation: UnitQuaternion<f64>| Isometry3::from_parts(Translation3::from(c), rotation);
    if let Some(shape) = body.shape() {
        let (geometry, rotation) = shape_geometry(shape);
        return vec![Visual {
            geometry,
            placement: at(rotation),
            color,
        }];
    }
    let mut out = Vec::new();
    let i = body.inertia();
    // A massless body (a frame, a rotor) has no equivalent box.
    if i.amax() > 0.0 && body.mass() > 0.0 {
        let eig = SymmetricEigen::new(*i);
        let mut axes = eig.eigenvectors;
        // A proper rotation: flip one axis if the eigenvectors are left-handed.
        if axes.determinant() < 0.0 {
            axes.column_mut(2).neg_mut();
        }
        let m = body.mass();
        let p = eig.eigenvalues;
        let edge = |a: f64, b: f64, c: f64| (6.0 * (b + c - a) / m).max(0.0).sqrt();
        let size = Vector3::new(
            edge(p[0], p[1], p[2]),
            edge(p[1], p[2], p[0]),
            edge(p[2], p[0], p[1]),
        );
        let rotation = UnitQuaternion::from_matrix(&axes);
        out.push(Visual {
            geometry: Geometry::Box { size },
            placement: at(rotation),
            color,
        });
    } else {
        out.push(Visual {
            geometry: Geometry::Sphere {
                radius: 0.05 * size,
            },
            placement: at(UnitQuaternion::identity()),
            color,
        });
    }
    let arm = c.norm();
    if arm > 1e-9 * size {
        out.push(Visual {
            geometry: Geometry::Rod {
                length: arm,
                radius: 0.01 * size,
            },
            placement: Isometry3::from_parts(Translation3::from(0.5 * c), z_to(&(c / arm))),
            color,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Joint, ModelBuilder, Parent};
    use approx::assert_relative_eq;
    use nalgebra::Matrix3;

    #[test]
    fn equivalent_box_reproduces_the_inertia() {
        // An inertia given as a tensor, rotated off the body axes: the
        // default box, along its principal axes, has the same tensor.
        let r = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.7);
        let box_i = Matrix3::from_diagonal(&Vector3::new(0.13, 0.10, 0.05)) * (2.0 / 12.0);
        let tensor =
            r.to_rotation_matrix().matrix() * box_i * r.to_rotation_matrix().matrix().transpose();
        let mut b = ModelBuilder::new();
        let id = b
            .add_body(
                Body::new("b", 2.0, Vector3::zeros(), tensor).unwrap(),
                Parent::Ground,
                Joint::free("f"),
            )
            .unwrap();
        let model = b.build().unwrap();
        let visuals = VisualModel::from_model(&model);
        let v = visuals.visuals(id).unwrap();
        assert_eq!(v.len(), 1);
        let Geometry::Box { size } = v[0].geometry else {
            panic!("expected a box")
        };
        let cube = Body::cuboid("c", 2.0, size).unwrap();
        let rot = v[0].placement.rotation.to_rotation_matrix();
        let back = rot.matrix() * cube.inertia() * rot.matrix().transpose();
        assert_relative_eq!(back, tensor, epsilon = 1e-14);
    }

    #[test]
    fn shapes_and_point_masses_get_their_solids() {
        let mut b = ModelBuilder::new();
        let rod = b
            .add_body(
                Body::slender_rod("rod", 1.0, 2.0, -Vector3::z())
                    .unwrap()
                    .with_center_of_mass(Vector3::new(0.0, 0.0, -1.0))
                    .unwrap(),
                Parent::Ground,
                Joint::revolute("hinge", Vector3::x()),
            )
            .unwrap();
        let bob = b
            .add_body(
                Body::point_mass("bob", 1.0)
                    .unwrap()
                    .with_center_of_mass(Vector3::new(0.0, 0.0, -1.0))
                    .unwrap(),
                rod,
                Joint::fixed("weld").with_parent_placement(Isometry3::translation(0.0, 0.0, -2.0)),
            )
            .unwrap();
        let model = b.build().unwrap();
        let visuals = VisualModel::from_model(&model);
        let v = visuals.visuals(rod).unwrap();
        assert_eq!(v.len(), 1);
        assert_eq!(
            v[0].geometry,
            Geometry::Rod {
                length: 2.0,
                radius: 0.04
            }
        );
        // The rod's z axis is mapped onto the body's -z axis, at the mass centre.
        assert_relative_eq!(
            v[0].placement * Vector3::z(),
            -Vector3::z(),
            epsilon = 1e-15
        );
        assert_relative_eq!(
            v[0].placement.translation.vector,
            Vector3::new(0.0, 0.0, -1.0)
        );
        // Model size: the 2 m joint offset and the 2 m rod.
        let v = visuals.visuals(bob).unwrap();
        assert_eq!(v[0].geometry, Geometry::Sphere { radius: 0.1 });
        assert_eq!(
            v[1].geometry,
            Geometry::Rod {
                length: 1.0,
                radius: 0.02
            }
        );
        assert_relative_eq!(
            v[1].placement.translation.vector,
            Vector3::new(0.0, 0.0, -0.5)
        );
        assert!(matches!(
            visuals.visuals(BodyId {
                index: 5,
                model: bob.model,
            }),
            Err(VisualError::UnknownBody {
                index: 5,
                bodies: 2
            })
        ));
    }

    #[test]
    fn bad_geometry_is_refused() {
        for g in [
            Geometry::Sphere { radius: -1.0 },
            Geometry::Box {
                size: Vector3::new(1.0, f64::NAN, 1.0),
            },
            Geometry::Cylinder {
                radius: 1.0,
                length: f64::INFINITY,
            },
        ] {
            assert!(matches!(
                Visual::new(g, Isometry3::identity(), Color::rgb(0, 0, 0)),
                Err(VisualError::InvalidParameter { .. })
            ));
        }
    }
}
